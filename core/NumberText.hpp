#pragma once
// A number as a physicist writes it in a log or an error line: 6 significant digits, no
// trailing zeros ("0.1", "21", "1e-06"), where std::to_string(double) would write "0.100000".
#include <sstream>
#include <string>

namespace repose {

inline std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace repose
