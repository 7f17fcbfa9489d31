#include "core/ConfigReader.hpp"

#include <toml++/toml.h>

#include <set>
#include <sstream>

namespace repose {

struct ConfigDocument::Impl {
  toml::table root;
  std::string name;
};

namespace {
// "FILE:LINE"; a value that --set put there has no line in the file (toml++ gives line 0), and
// an absent key of an absent section neither.
std::string where(const std::string& file, int line, const std::string& set_key) {
  if (line > 0) return file + ":" + std::to_string(line);
  return set_key.empty() ? file : file + " (--set " + set_key + ")";
}
}  // namespace

struct ConfigTable::Impl {
  const toml::table* table = nullptr;
  std::string section, file;
  int line = 0;
  std::set<std::string> used;

  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
    const std::string name = section + "." + key;
    throw ConfigError(where(file, n ? int(n->source().begin.line) : line, n ? name : "") + ": key '" + name + "' " + what);
  }
  const toml::node* node(const char* key) {
    used.insert(key);
    return table ? table->get(key) : nullptr;
  }
  // A number (integer or float) in [lo, hi]; integers only when `integral`.
  bool number(const char* key, double& out, double lo, double hi, bool integral) {
    const toml::node* n = node(key);
    if (!n) return false;
    if (n->is_integer()) out = double(*n->value<std::int64_t>());
    else if (n->is_floating_point() && !integral) out = *n->value<double>();
    else fail(n, key, integral ? "must be an integer" : "must be a number");
    if (!(out >= lo && out <= hi)) {
      std::ostringstream m;
      m << "is " << out << ", allowed range [" << lo << ", " << hi << "]";
      fail(n, key, m.str());
    }
    return true;
  }
};

void ConfigTable::get(const char* key, double& out, double lo, double hi) { impl_->number(key, out, lo, hi, false); }
void ConfigTable::get(const char* key, long& out, double lo, double hi) {
  double v;
  if (impl_->number(key, v, lo, hi, true)) out = long(v);
}
void ConfigTable::get(const char* key, int& out, double lo, double hi) {
  double v;
  if (impl_->number(key, v, lo, hi, true)) out = int(v);
}
void ConfigTable::get(const char* key, std::uint64_t& out, double lo, double hi) {
  double v;
  if (impl_->number(key, v, lo, hi, true)) out = std::uint64_t(v);
}
void ConfigTable::get(const char* key, bool& out) {
  if (const toml::node* n = impl_->node(key)) {
    if (!n->is_boolean()) impl_->fail(n, key, "must be true or false");
    out = *n->value<bool>();
  }
}
void ConfigTable::get(const char* key, std::string& out) {
  if (const toml::node* n = impl_->node(key)) {
    if (!n->is_string()) impl_->fail(n, key, "must be a string");
    out = *n->value<std::string>();
  }
}
void ConfigTable::path(const char* key, std::string& out) {
  if (!has(key)) return;
  get(key, out);
  if (out.empty()) impl_->fail(impl_->node(key), key, "is empty; give a file name");
}
void ConfigTable::choice(const char* key, std::string& out, const std::vector<std::string>& allowed) {
  get(key, out);
  for (const auto& a : allowed) if (a == out) return;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  impl_->fail(impl_->table ? impl_->table->get(key) : nullptr, key, "is '" + out + "', allowed: " + list);
}
bool ConfigTable::has(const char* key) const { return impl_->table && impl_->table->get(key); }
void ConfigTable::require(const char* key) const {
  if (!has(key)) impl_->fail(nullptr, key, "is required");
}
void ConfigTable::reject_unknown() const {
  if (!impl_->table) return;
  for (const auto& [k, v] : *impl_->table) {
    const std::string key(k.str());
    if (impl_->used.count(key)) continue;
    std::string list;
    for (const auto& u : impl_->used) list += (list.empty() ? "" : ", ") + u;
    impl_->fail(&v, key, "is not a known key (allowed: " + list + ")");
  }
}
void ConfigTable::fail(const char* key, const std::string& what) const {
  impl_->fail(impl_->table ? impl_->table->get(key) : nullptr, key, what);
}

namespace {
void apply_override(toml::table& root, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + ov + ": expected key=value, e.g. contact.mu=0.3");
  const std::string path = ov.substr(0, eq), value = ov.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    try {
      parsed = toml::parse("v = \"" + value + "\"");  // a bare word is taken as a string
    } catch (const toml::parse_error& e) {
      throw ConfigError("--set " + ov + ": cannot parse the value: " + std::string(e.description()));
    }
  }
  toml::table* t = &root;
  std::string rest = path;
  for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
    const std::string part = rest.substr(0, dot);
    rest = rest.substr(dot + 1);
    if (!t->get(part)) t->insert(part, toml::table{});
    t = t->get(part)->as_table();
    if (!t) throw ConfigError("--set " + ov + ": '" + part + "' is not a table");
  }
  t->insert_or_assign(rest, *parsed.get("v"));
}
}  // namespace

ConfigDocument::ConfigDocument(const std::string& text, const std::string& name, const std::vector<std::string>& overrides)
    : impl_(std::make_unique<Impl>()) {
  impl_->name = name;
  try {
    impl_->root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw ConfigError(name + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  for (const auto& ov : overrides) apply_override(impl_->root, ov);
}

ConfigDocument::~ConfigDocument() = default;

ConfigTable ConfigDocument::table(const char* section) const {
  ConfigTable t;
  t.impl_ = std::make_shared<ConfigTable::Impl>();
  t.impl_->table = impl_->root[section].as_table();
  t.impl_->section = section;
  t.impl_->file = impl_->name;
  t.impl_->line = t.impl_->table ? int(t.impl_->table->source().begin.line) : 0;
  return t;
}

void ConfigDocument::only_sections(const std::vector<std::string>& sections) const {
  std::string list;
  for (const auto& s : sections) list += (list.empty() ? "" : ", ") + s;
  for (const auto& [k, v] : impl_->root) {
    const std::string key(k.str());
    bool known = false;
    for (const auto& s : sections) known |= s == key;
    const std::string at = where(impl_->name, int(v.source().begin.line), key);
    if (!known) throw ConfigError(at + ": '" + key + "' is not a known section (allowed: " + list + ")");
    if (!v.is_table()) throw ConfigError(at + ": '" + key + "' must be a table ([" + key + "])");
  }
}

std::string ConfigDocument::effective_text(const std::vector<std::string>& omit) const {
  toml::table copy = impl_->root;
  for (const std::string& key : omit) {
    const auto dot = key.find('.');
    if (auto* t = copy[key.substr(0, dot)].as_table()) t->erase(key.substr(dot + 1));
  }
  std::ostringstream o;
  o << copy;
  return o.str();
}

}  // namespace repose
