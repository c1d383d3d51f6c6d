// Numbers in messages, reports and tables: `digits` significant digits in
// %g form, so that 0.1 prints as 0.1, 1e-300 as 1e-300 and 12345.6 (with 4
// digits) as 1.235e+04. One definition for every part, so that a value
// reads the same in an error message, a summary and a report.
#pragma once

#include <cstdio>
#include <string>

namespace usvtune {

inline std::string Num(double x, int digits = 4) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

}  // namespace usvtune
