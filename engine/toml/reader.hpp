#pragma once
// Typed, range-checked reading of a parsed TOML document into plain structs.
// Every read names its unit; every error names file:line, the key path, the value and
// what is allowed. Keys that no reader asked for are errors ("did you mean ...").
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <toml++/toml.h>

namespace servolife {

// An interval of allowed values, printed in error messages.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() {
    return {0.0, std::numeric_limits<double>::infinity(), false, false};
  }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range at_least(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), false, false};
  }

  bool contains(double x) const;
  std::string describe() const;
};

// What a reader asked for, one entry per reader call (present or not), for the generated
// config reference (`servolife config-keys`). Recorded by TableReader; costs a few strings per
// key at load time.
struct KeyDoc {
  enum class Query : std::uint8_t {
    read,     // a typed read: number, integer, text, boolean, numbers, table, array_of_tables
    has,      // has(): the reader only asked whether the key is present (so it is optional)
    is_text,  // is_text(): the reader accepts a string here (besides what it reads otherwise)
  };
  std::string path;     // dotted path, array-of-table indices dropped: "mission.phase[].name"
  std::string type;     // number, integer, string, boolean, array of numbers, table,
                        // array of tables; empty for Query::has
  std::string unit;     // as passed to the reader; empty when the reader takes none
  std::string allowed;  // Range::describe() or the allowed strings; empty when anything goes
  bool required = false;
  std::string default_value;  // the fallback of the *_or readers as text; empty otherwise
  Query query = Query::read;
};

// Shared state of one document: which key paths were read, which were asked for.
struct TomlDocument {
  std::string file;
  toml::table root;
  std::set<std::string> consumed;   // full dotted paths read as values or tables
  std::set<std::string> requested;  // full dotted paths any reader asked for
  std::vector<KeyDoc> key_docs;     // every reader call, in call order (outermost calls only)
  int record_depth = 0;             // > 0 while a TableReader call is running
  // What the Monte-Carlo life model reads (life_model_use): paths asked for through an ordinary
  // reader, and paths asked for only through a not_in_life_model() view (path -> why it is
  // inert). Uncertain inputs and study paths (sweep, elasticity, require) must name a key the
  // model reads.
  std::set<std::string> model_reads;
  std::map<std::string, std::string> inert;
  // The model choices: every string key read with a fixed set of values (a trajectory kind, a
  // gain model), path -> `path = "value" (file:line)`.
  std::map<std::string, std::string> choices;
  // Renamed keys: old full path -> {new full path, why}; an old key is an error naming the new.
  std::map<std::string, std::pair<std::string, std::string>> renamed;
};

// Whether the life model, as configured, reads the key at `path` (dotted, with array indices).
struct KeyUse {
  enum class Kind : std::uint8_t {
    read,      // a reader asked for it for the life model
    inert,     // read only for other commands, or superseded by a model choice
    not_read,  // no reader asked for it
  };
  Kind kind = Kind::not_read;
  std::string why;  // inert / not_read: what makes it so, naming the model choice and its line
};
KeyUse life_model_use(const TomlDocument& doc, std::string_view path);

std::shared_ptr<TomlDocument> parse_toml_string(std::string_view text, const std::string& name);

class TableReader {
 public:
  // Reader of the document's root table.
  explicit TableReader(std::shared_ptr<TomlDocument> doc);

  // Required values. `unit` is the unit the value is given in (documentation and messages).
  double number(std::string_view key, std::string_view unit, Range range = Range::any()) const;
  // Integers are checked against `range` and the limits of T exactly, before any conversion
  // (4294967297 is refused for an int, not wrapped to 1); the message and the key docs show
  // the range narrowed to T.
  template <class T = std::int64_t>
  T integer(std::string_view key, Range range = Range::any(), std::string_view unit = {}) const {
    return static_cast<T>(integer_in(key, range, unit, limits<T>::lo, limits<T>::hi));
  }
  std::string text(std::string_view key,
                   std::initializer_list<std::string_view> allowed = {}) const;
  bool boolean(std::string_view key) const;
  std::vector<double> numbers(std::string_view key, std::string_view unit,
                              Range range = Range::any()) const;

  // Optional values with a fallback.
  double number_or(std::string_view key, double fallback, std::string_view unit,
                   Range range = Range::any()) const;
  template <class T = std::int64_t>
  T integer_or(std::string_view key, std::type_identity_t<T> fallback, Range range = Range::any(),
               std::string_view unit = {}) const {
    return static_cast<T>(integer_in_or(key, static_cast<std::int64_t>(fallback), range, unit,
                                        limits<T>::lo, limits<T>::hi));
  }
  std::string text_or(std::string_view key, std::string_view fallback,
                      std::initializer_list<std::string_view> allowed = {}) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  // An optional array of numbers; absent: empty.
  std::vector<double> numbers_or_empty(std::string_view key, std::string_view unit,
                                       Range range = Range::any()) const;

  bool has(std::string_view key) const;
  bool is_text(std::string_view key) const;       // present and a string
  TableReader table(std::string_view key) const;  // required sub-table
  std::optional<TableReader> optional_table(std::string_view key) const;
  std::vector<TableReader> array_of_tables(std::string_view key) const;  // [[key]]
  std::vector<std::string> keys() const;  // keys present in this table (marks none as read)

  // A number whose default is computed from other keys (engine/config/derived_params.hpp):
  // NaN when absent, until resolve_derived gives it the formula's value. The config reference
  // shows "derived: `formula`" as its default.
  double derived_number(std::string_view key, std::string_view unit, Range range,
                        std::string_view formula) const;

  // This table, read for other commands than the Monte-Carlo life model: every key asked for
  // through the view (and its sub-tables) is recorded as inert, `why` saying which model
  // choice makes it so (TomlDocument::inert).
  TableReader not_in_life_model(std::string why) const;

  // Location text "file:line:col" of a key (or of this table when key is empty).
  std::string where(std::string_view key = {}) const;
  std::string path(std::string_view key) const;     // dotted path of a key in this table
  std::string line_of(std::string_view key) const;  // "file:line" for messages
  const std::string& file() const { return doc_->file; }

  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

  // After all readers are done: every key in the document must have been read.
  void reject_unused() const;

 private:
  // The values of T a TOML integer (int64) can hold.
  template <class T>
  struct limits {
    static_assert(std::is_integral_v<T> && sizeof(T) <= 8);
    static constexpr std::int64_t lo =
        std::is_signed_v<T> ? static_cast<std::int64_t>(std::numeric_limits<T>::min()) : 0;
    static constexpr std::int64_t hi =
        static_cast<std::uint64_t>(std::numeric_limits<T>::max()) >
                static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
            ? std::numeric_limits<std::int64_t>::max()
            : static_cast<std::int64_t>(std::numeric_limits<T>::max());
  };
  std::int64_t integer_in(std::string_view key, Range range, std::string_view unit,
                          std::int64_t tmin, std::int64_t tmax) const;
  std::int64_t integer_in_or(std::string_view key, std::int64_t fallback, Range range,
                             std::string_view unit, std::int64_t tmin, std::int64_t tmax) const;
  std::string misspelling_hint(std::string_view key) const;
  TableReader(std::shared_ptr<TomlDocument> doc, const toml::table* table, std::string prefix,
              toml::source_region region);
  const toml::node* find(std::string_view key) const;
  const toml::node& require(std::string_view key) const;
  void mark(std::string_view key) const;
  // Append `doc` for `key` to the document's key_docs (callers record outermost calls only).
  void record(std::string_view key, KeyDoc doc) const;

  std::shared_ptr<TomlDocument> doc_;
  const toml::table* table_;
  std::string prefix_;
  toml::source_region region_;
  std::string inert_why_;  // non-empty: a not_in_life_model() view
};

// The key of `keys` that `message` quotes ('key'), else `fallback`: an error found after the
// keys were read (a distribution's "unknown parameter 'upperq'") is reported at that key.
std::string key_quoted_in(std::string_view message, const std::vector<std::string>& keys,
                          std::string_view fallback);

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace servolife
