// libFuzzer target: the TOML configuration reader. Any input must either parse or raise a
// ConfigError (with a message); nothing else may happen (crash, hang, other exception, leak).
// The first line, if it starts with "--set ", is taken as an override ("dotted.key=value").
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/ConfigReader.hpp"

using repose::ConfigError;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  if (text.rfind("--set ", 0) == 0) {
    const auto eol = text.find('\n');
    overrides.push_back(text.substr(6, eol == std::string::npos ? std::string::npos : eol - 6));
    text = eol == std::string::npos ? "" : text.substr(eol + 1);
  }
  try {
    const repose::ConfigDocument doc(text, "fuzz.toml", overrides);
    try { doc.only_sections({"scene", "contact", "run"}); } catch (const ConfigError&) {}
    for (const char* section : {"scene", "contact", "run"}) {
      repose::ConfigTable t = doc.table(section);
      double x = 0;
      long n = 0;
      bool b = false;
      std::string s;
      try { t.get("lx", x, 0, 1e6); } catch (const ConfigError&) {}
      try { t.get("steps", n, 0, 1e12); } catch (const ConfigError&) {}
      try { t.get("friction", b); } catch (const ConfigError&) {}
      try { t.choice("model", s, {"hooke", "hertz"}); } catch (const ConfigError&) {}
      try { t.reject_unknown(); } catch (const ConfigError&) {}
    }
    (void)doc.effective_text({"run.steps"});
  } catch (const ConfigError&) {
  }
  return 0;
}
