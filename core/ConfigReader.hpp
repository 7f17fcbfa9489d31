#pragma once
// Typed, validated access to a TOML document (toml++ underneath, hidden here so that this is the
// only file that includes it: toml++ does not compile under nvcc, and this file is built as host
// code). Every failure is a ConfigError "FILE:LINE: key 'section.key' ..." naming what is allowed.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace repose {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ConfigDocument;

// One table ([section]) of a document. Each get() marks its key as known; reject_unknown() then
// reports any other key. Absent keys leave `out` (the default) untouched.
class ConfigTable {
 public:
  void get(const char* key, double& out, double lo = -1e300, double hi = 1e300);
  void get(const char* key, long& out, double lo, double hi);
  void get(const char* key, int& out, double lo, double hi);
  void get(const char* key, std::uint64_t& out, double lo, double hi);
  void get(const char* key, bool& out);
  void get(const char* key, std::string& out);
  // A file name: a string that is not empty.
  void path(const char* key, std::string& out);
  void choice(const char* key, std::string& out, const std::vector<std::string>& allowed);
  bool has(const char* key) const;
  void require(const char* key) const;
  void reject_unknown() const;
  [[noreturn]] void fail(const char* key, const std::string& what) const;

 private:
  friend class ConfigDocument;
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

class ConfigDocument {
 public:
  // Parses `text` (named `name` in messages) and applies overrides "dotted.key=toml-value".
  ConfigDocument(const std::string& text, const std::string& name, const std::vector<std::string>& overrides);
  ~ConfigDocument();
  ConfigTable table(const char* section) const;  // an empty table when the section is absent
  // Fails on a top-level key that is not one of `sections`, or a section that is not a table.
  void only_sections(const std::vector<std::string>& sections) const;
  // The document after overrides, as TOML, without the dotted keys in `omit`.
  std::string effective_text(const std::vector<std::string>& omit = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace repose
