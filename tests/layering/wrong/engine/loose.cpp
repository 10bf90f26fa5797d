// Fixture: a file directly in engine/, in no folder.
