#include "engine/toml/reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "engine/toml/limits.hpp"
#include "engine/util/input_error.hpp"

namespace servolife {

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "any finite number";
  if (has_lo && !has_hi) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
  if (!has_lo && has_hi) return fmt::format("{} {}", hi_open ? "<" : "<=", hi);
  return fmt::format("{}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
      diag = up;
    }
  }
  return row[b.size()];
}

namespace {

bool bare_key(std::string_view k) {
  if (k.empty()) return false;
  return std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// Key names are bare: a quoted "a.b" (or "a[0]") would alias the path a.b in the consumed-key
// bookkeeping and slip past the unknown-key check.
void check_key_names(const std::string& file, const toml::table& table, const std::string& at) {
  for (const auto& [k, v] : table) {
    if (!bare_key(k.str())) {
      const auto& b = k.source().begin.line != 0 ? k.source().begin : v.source().begin;
      throw InputError(fmt::format(
          "{}:{}:{}: key {} in {}: a key name may hold only ASCII letters, digits, '_' and '-' "
          "(a quoted \"a.b\" is one key named a.b, not the key b of table a)",
          file, b.line, b.column, quoted_text(k.str()),
          at.empty() ? "the top level" : "[" + at + "]"));
    }
    const std::string full = at.empty() ? std::string(k.str()) : at + "." + std::string(k.str());
    if (const auto* t = v.as_table()) {
      check_key_names(file, *t, full);
    } else if (const auto* arr = v.as_array()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        if (const auto* e = arr->get(i)->as_table()) {
          check_key_names(file, *e, fmt::format("{}[{}]", full, i));
        }
      }
    }
  }
}

std::shared_ptr<TomlDocument> make_document(std::string_view text, const std::string& name) {
  check_config_text(text, name);  // size and nesting, before toml++ recurses into them
  auto doc = std::make_shared<TomlDocument>();
  doc->file = name;
  try {
    doc->root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", name, b.line, b.column,
                                 bounded_text(e.description(), 4 * kMaxQuotedChars)));
  }
  check_key_names(name, doc->root, "");
  return doc;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    default:
      return "an unsupported value";
  }
}

std::string value_text(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string()) {
    os << quoted_text(n.as_string()->get());
  } else if (n.is_table()) {
    os << "{...}";
  } else if (n.is_array()) {
    os << "[...]";
  } else {
    n.visit([&os](const auto& v) { os << v; });
  }
  return os.str();
}

std::optional<double> as_number(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

std::string join_allowed(std::initializer_list<std::string_view> allowed) {
  std::string out;
  for (auto a : allowed) {
    if (!out.empty()) out += ", ";
    out += fmt::format("\"{}\"", a);
  }
  return out;
}

// Marks the outermost TableReader call of a document, so that number_or (which calls has and
// number) records one KeyDoc, not three.
class RecordScope {
 public:
  explicit RecordScope(TomlDocument& doc) : doc_(doc), outer_(doc.record_depth++ == 0) {}
  ~RecordScope() { --doc_.record_depth; }
  RecordScope(const RecordScope&) = delete;
  RecordScope& operator=(const RecordScope&) = delete;
  bool outer() const { return outer_; }

 private:
  TomlDocument& doc_;
  bool outer_;
};

KeyDoc key_doc(std::string type, std::string_view unit, std::string allowed, bool required,
               std::string default_value = {}, KeyDoc::Query query = KeyDoc::Query::read) {
  KeyDoc d;
  d.type = std::move(type);
  d.unit = std::string(unit);
  d.allowed = std::move(allowed);
  d.required = required;
  d.default_value = std::move(default_value);
  d.query = query;
  return d;
}

// "mission.phase[3].name" -> "mission.phase[].name"
std::string drop_indices(const std::string& path) {
  std::string out;
  out.reserve(path.size());
  bool in_index = false;
  for (const char ch : path) {
    if (ch == '[') in_index = true;
    if (ch == ']') in_index = false;
    if (!in_index || ch == '[') out += ch;
  }
  return out;
}

}  // namespace

std::shared_ptr<TomlDocument> parse_toml_string(std::string_view text, const std::string& name) {
  return make_document(text, name);
}

TableReader::TableReader(std::shared_ptr<TomlDocument> doc)
    : doc_(std::move(doc)), table_(&doc_->root), region_(doc_->root.source()) {}

TableReader::TableReader(std::shared_ptr<TomlDocument> doc, const toml::table* table,
                         std::string prefix, toml::source_region region)
    : doc_(std::move(doc)), table_(table), prefix_(std::move(prefix)), region_(region) {}

std::string TableReader::path(std::string_view key) const {
  if (prefix_.empty()) return std::string(key);
  if (key.empty()) return prefix_;
  return prefix_ + "." + std::string(key);
}

const toml::node* TableReader::find(std::string_view key) const {
  std::string full = path(key);
  doc_->requested.insert(full);
  if (inert_why_.empty()) {
    doc_->model_reads.insert(std::move(full));
  } else {
    doc_->inert.emplace(std::move(full), inert_why_);
  }
  return table_->get(key);
}

TableReader TableReader::not_in_life_model(std::string why) const {
  TableReader view = *this;
  view.inert_why_ = std::move(why);
  return view;
}

double TableReader::derived_number(std::string_view key, std::string_view unit, Range range,
                                   std::string_view formula) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) {
    record(key,
           key_doc("number", unit, range.describe(), false, fmt::format("derived: {}", formula)));
  }
  if (!has(key)) return std::numeric_limits<double>::quiet_NaN();
  return number(key, unit, range);
}

void TableReader::mark(std::string_view key) const {
  doc_->consumed.insert(path(key));
}

void TableReader::record(std::string_view key, KeyDoc doc) const {
  doc.path = drop_indices(path(key));
  doc_->key_docs.push_back(std::move(doc));
}

std::string TableReader::where(std::string_view key) const {
  toml::source_position pos = region_.begin;
  if (!key.empty()) {
    if (const auto* n = table_->get(key)) pos = n->source().begin;
  }
  if (pos.line == 0) return doc_->file;
  return fmt::format("{}:{}:{}", doc_->file, pos.line, pos.column);
}

std::string TableReader::line_of(std::string_view key) const {
  toml::source_position pos = region_.begin;
  if (!key.empty()) {
    if (const auto* n = table_->get(key)) pos = n->source().begin;
  }
  if (pos.line == 0) return doc_->file;
  return fmt::format("{}:{}", doc_->file, pos.line);
}

void TableReader::fail(std::string_view key, std::string_view message) const {
  // A key that is absent may be misspelt (a cross-field rule on a defaulted key fails first).
  const std::string hint =
      !key.empty() && table_->get(key) == nullptr ? misspelling_hint(key) : std::string();
  throw InputError(fmt::format("{}: key '{}': {}{}", line_of(key), path(key), message, hint));
}

// A present key of this table that no reader asked for yet and that is close to the missing
// `key` is likely its misspelling: named here, as reject_unused would only run afterwards.
// Within a quarter of the key's length in edits (at least one); a key under 6 characters only
// by one inserted or deleted character or by case (one substitution turns Kt into Km, which
// is a real key that may simply not be read yet).
std::string TableReader::misspelling_hint(std::string_view key) const {
  // A renamed key of this table present under its old name (TomlDocument::renamed).
  for (const auto& [old_path, to] : doc_->renamed) {
    const auto dot = old_path.rfind('.');
    if (to.first != path(key) || dot == std::string::npos || old_path.substr(0, dot) != prefix_) {
      continue;
    }
    const std::string_view leaf = std::string_view(old_path).substr(dot + 1);
    if (const toml::node* found = table_->get(leaf)) {
      return fmt::format("; found '{}' at {}:{}: it was renamed '{}' ({})", leaf, doc_->file,
                         found->source().begin.line, key, to.second);
    }
  }
  const auto fold = [](std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::size_t max_edits = std::max<std::size_t>(1, key.size() / 4);
  const toml::key* best = nullptr;
  const toml::node* best_node = nullptr;
  std::size_t best_d = max_edits + 1;
  for (const auto& [k, v] : *table_) {
    const std::string_view name = k.str();
    if (doc_->requested.count(path(name))) continue;
    const std::size_t len_diff =
        name.size() > key.size() ? name.size() - key.size() : key.size() - name.size();
    if (len_diff > max_edits) continue;
    std::size_t d = fold(name) == fold(key) ? 0 : edit_distance(name, key);
    if (key.size() < 6 && d > 0 && len_diff != 1) continue;
    if (d < best_d) {
      best_d = d;
      best = &k;
      best_node = &v;
    }
  }
  if (best == nullptr) return {};
  return fmt::format("; found unknown key '{}' at {}:{}: did you mean '{}'?",
                     bounded_text(best->str()), doc_->file, best_node->source().begin.line, key);
}

const toml::node& TableReader::require(std::string_view key) const {
  const toml::node* n = find(key);
  if (n == nullptr) {
    const std::string where_table = prefix_.empty() ? "the top level" : "[" + prefix_ + "]";
    // The table's header line (the root table has none worth naming).
    const std::string at = prefix_.empty() ? doc_->file : line_of({});
    std::string msg =
        fmt::format("{}: missing required key '{}' in {}", at, path(key), where_table);
    msg += misspelling_hint(key);
    throw InputError(msg);
  }
  return *n;
}

bool TableReader::has(std::string_view key) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("", "", "", false, "", KeyDoc::Query::has));
  return find(key) != nullptr;
}

bool TableReader::is_text(std::string_view key) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("string", "", "", false, "", KeyDoc::Query::is_text));
  const toml::node* n = find(key);
  return n != nullptr && n->is_string();
}

double TableReader::number(std::string_view key, std::string_view unit, Range range) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("number", unit, range.describe(), true));
  const toml::node& n = require(key);
  const auto v = as_number(n);
  if (!v) {
    fail(key,
         fmt::format("expected a number{}, got {} {}",
                     unit.empty() ? "" : fmt::format(" in {}", unit), type_name(n), value_text(n)));
  }
  if (!range.contains(*v)) {
    fail(key, fmt::format("value {}{} is out of range; allowed: {}", *v,
                          unit.empty() ? "" : fmt::format(" {}", unit), range.describe()));
  }
  mark(key);
  return *v;
}

double TableReader::number_or(std::string_view key, double fallback, std::string_view unit,
                              Range range) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) {
    record(key, key_doc("number", unit, range.describe(), false, fmt::format("{}", fallback)));
  }
  return has(key) ? number(key, unit, range) : fallback;
}

namespace {

// `range` narrowed to a target type's [tmin, tmax] where the type is narrower than int64.
Range narrowed(Range range, std::int64_t tmin, std::int64_t tmax) {
  if (tmin != std::numeric_limits<std::int64_t>::min() && range.lo <= static_cast<double>(tmin)) {
    range.lo = static_cast<double>(tmin);
    range.lo_open = false;
  }
  if (tmax != std::numeric_limits<std::int64_t>::max() && range.hi >= static_cast<double>(tmax)) {
    range.hi = static_cast<double>(tmax);
    range.hi_open = false;
  }
  return range;
}

// Exact membership of an int64 (long double holds every int64 and every double exactly).
bool contains_exactly(const Range& r, std::int64_t v, std::int64_t tmin, std::int64_t tmax) {
  if (v < tmin || v > tmax) return false;
  const auto x = static_cast<long double>(v);
  const auto lo = static_cast<long double>(r.lo);
  const auto hi = static_cast<long double>(r.hi);
  return (r.lo_open ? x > lo : x >= lo) && (r.hi_open ? x < hi : x <= hi);
}

}  // namespace

std::int64_t TableReader::integer_in(std::string_view key, Range range, std::string_view unit,
                                     std::int64_t tmin, std::int64_t tmax) const {
  const Range allowed = narrowed(range, tmin, tmax);
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("integer", unit, allowed.describe(), true));
  const toml::node& n = require(key);
  const auto* i = n.as_integer();
  if (i == nullptr) {
    fail(key, fmt::format("expected an integer, got {} {}", type_name(n), value_text(n)));
  }
  const auto v = i->get();
  if (!contains_exactly(allowed, v, tmin, tmax)) {
    fail(key, fmt::format("value {}{} is out of range; allowed: {}", v,
                          unit.empty() ? "" : fmt::format(" {}", unit), allowed.describe()));
  }
  mark(key);
  return v;
}

std::int64_t TableReader::integer_in_or(std::string_view key, std::int64_t fallback, Range range,
                                        std::string_view unit, std::int64_t tmin,
                                        std::int64_t tmax) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) {
    record(key, key_doc("integer", unit, narrowed(range, tmin, tmax).describe(), false,
                        fmt::format("{}", fallback)));
  }
  return has(key) ? integer_in(key, range, unit, tmin, tmax) : fallback;
}

std::string TableReader::text(std::string_view key,
                              std::initializer_list<std::string_view> allowed) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("string", "", join_allowed(allowed), true));
  const toml::node& n = require(key);
  const auto* s = n.as_string();
  if (s == nullptr) {
    fail(key, fmt::format("expected a string{}, got {} {}",
                          allowed.size() ? fmt::format(" (one of {})", join_allowed(allowed)) : "",
                          type_name(n), value_text(n)));
  }
  const std::string v = s->get();
  if (allowed.size() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    fail(key, fmt::format("value {} is not allowed; allowed: {}", quoted_text(v),
                          join_allowed(allowed)));
  }
  mark(key);
  if (allowed.size()) {
    doc_->choices[path(key)] = fmt::format("{} = \"{}\" ({})", path(key), v, line_of(key));
  }
  return v;
}

std::string TableReader::text_or(std::string_view key, std::string_view fallback,
                                 std::initializer_list<std::string_view> allowed) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) {
    record(key,
           key_doc("string", "", join_allowed(allowed), false, fmt::format("\"{}\"", fallback)));
  }
  return has(key) ? text(key, allowed) : std::string(fallback);
}

bool TableReader::boolean(std::string_view key) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("boolean", "", "true, false", true));
  const toml::node& n = require(key);
  const auto* b = n.as_boolean();
  if (b == nullptr) {
    fail(key, fmt::format("expected true or false, got {} {}", type_name(n), value_text(n)));
  }
  mark(key);
  return b->get();
}

bool TableReader::boolean_or(std::string_view key, bool fallback) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) {
    record(key, key_doc("boolean", "", "true, false", false, fallback ? "true" : "false"));
  }
  return has(key) ? boolean(key) : fallback;
}

std::vector<double> TableReader::numbers_or_empty(std::string_view key, std::string_view unit,
                                                  Range range) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) {
    record(key, key_doc("array of numbers", unit, range.describe(), false, "[] (none)"));
  }
  return has(key) ? numbers(key, unit, range) : std::vector<double>{};
}

std::vector<double> TableReader::numbers(std::string_view key, std::string_view unit,
                                         Range range) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("array of numbers", unit, range.describe(), true));
  const toml::node& n = require(key);
  const auto* arr = n.as_array();
  if (arr == nullptr) {
    fail(key,
         fmt::format("expected an array of numbers{}, got {} {}",
                     unit.empty() ? "" : fmt::format(" in {}", unit), type_name(n), value_text(n)));
  }
  std::vector<double> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto v = as_number(*arr->get(i));
    if (!v) {
      fail(key, fmt::format("element {} is {}, expected a number", i, type_name(*arr->get(i))));
    }
    if (!range.contains(*v)) {
      fail(key, fmt::format("element {} = {}{} is out of range; allowed: {}", i, *v,
                            unit.empty() ? "" : fmt::format(" {}", unit), range.describe()));
    }
    out.push_back(*v);
  }
  mark(key);
  return out;
}

TableReader TableReader::table(std::string_view key) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("table", "", "", true));
  const toml::node& n = require(key);
  const auto* t = n.as_table();
  if (t == nullptr) fail(key, fmt::format("expected a table, got {}", type_name(n)));
  mark(key);
  TableReader sub(doc_, t, path(key), t->source());
  sub.inert_why_ = inert_why_;
  return sub;
}

std::optional<TableReader> TableReader::optional_table(std::string_view key) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("table", "", "", false));
  if (!has(key)) return std::nullopt;
  return table(key);
}

std::vector<TableReader> TableReader::array_of_tables(std::string_view key) const {
  const RecordScope scope(*doc_);
  if (scope.outer()) record(key, key_doc("array of tables", "", "", true));
  const toml::node& n = require(key);
  const auto* arr = n.as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) {
    fail(key, fmt::format("expected an array of tables ([[{}]]), got {}", path(key), type_name(n)));
  }
  mark(key);
  std::vector<TableReader> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* t = arr->get(i)->as_table();
    out.push_back(TableReader(doc_, t, fmt::format("{}[{}]", path(key), i), t->source()));
    out.back().inert_why_ = inert_why_;
  }
  return out;
}

std::string key_quoted_in(std::string_view message, const std::vector<std::string>& keys,
                          std::string_view fallback) {
  for (const std::string& k : keys) {
    if (message.find("'" + k + "'") != std::string_view::npos) return k;
  }
  return std::string(fallback);
}

std::vector<std::string> TableReader::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : *table_) out.emplace_back(k.str());
  return out;
}

namespace {

void check_table(const TomlDocument& doc, const toml::table& table, const std::string& prefix) {
  for (const auto& [k, v] : table) {
    const std::string full =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (!doc.consumed.count(full)) {
      // Suggest the closest key that some reader asked for in the same table.
      std::string best;
      std::size_t best_d = 4;
      for (const auto& r : doc.requested) {
        const auto dot = r.rfind('.');
        const std::string parent = dot == std::string::npos ? "" : r.substr(0, dot);
        const std::string leaf = dot == std::string::npos ? r : r.substr(dot + 1);
        if (parent != prefix) continue;
        const std::size_t a = leaf.size();
        const std::size_t b = k.str().size();
        if ((a > b ? a - b : b - a) >= best_d) continue;  // at least that many edits
        const auto d = edit_distance(leaf, k.str());
        if (d < best_d) {
          best_d = d;
          best = leaf;
        }
      }
      const auto& b = v.source().begin;
      std::string msg =
          fmt::format("{}:{}:{}: unknown key '{}'", doc.file, b.line, b.column, bounded_text(full));
      if (const auto r = doc.renamed.find(full); r != doc.renamed.end()) {
        msg += fmt::format(": it was renamed '{}' ({})", r->second.first, r->second.second);
      } else if (!best.empty()) {
        msg += fmt::format(" (did you mean '{}'?)", best);
      }
      throw InputError(msg);
    }
    if (const auto* t = v.as_table()) {
      check_table(doc, *t, full);
    } else if (const auto* arr = v.as_array(); arr && arr->is_array_of_tables()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        check_table(doc, *arr->get(i)->as_table(), fmt::format("{}[{}]", full, i));
      }
    }
  }
}

}  // namespace

void TableReader::reject_unused() const {
  check_table(*doc_, doc_->root, "");
}

KeyUse life_model_use(const TomlDocument& doc, std::string_view path) {
  const std::string p(path);
  if (doc.model_reads.count(p)) return {KeyUse::Kind::read, {}};
  if (const auto it = doc.inert.find(p); it != doc.inert.end()) {
    return {KeyUse::Kind::inert, it->second};
  }
  // Not asked for: name the model choices of its table (the trajectory kind, the gain model).
  const auto dot = p.rfind('.');
  const std::string table = dot == std::string::npos ? "" : p.substr(0, dot);
  const std::string leaf = dot == std::string::npos ? p : p.substr(dot + 1);
  std::string choices;
  for (const auto& [key, text] : doc.choices) {
    const auto kdot = key.rfind('.');
    if ((kdot == std::string::npos ? "" : key.substr(0, kdot)) != table) continue;
    choices += (choices.empty() ? "" : ", ") + text;
  }
  if (choices.empty()) {
    return {KeyUse::Kind::not_read, fmt::format("no reader of [{}] asks for '{}'",
                                                table.empty() ? "top level" : table, leaf)};
  }
  return {KeyUse::Kind::not_read, fmt::format("{} reads no '{}'", choices, leaf)};
}

}  // namespace servolife
