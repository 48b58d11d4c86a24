// The unit tests' check harness: count the failed checks, print each on one line of stderr, and
// turn the count into the exit code. Header-only, standard library only: every test can use it,
// whichever kernel layer it links.
#ifndef uvrUnitTest_h
#define uvrUnitTest_h

#include <cmath>
#include <cstdio>
#include <string>

namespace uvrtest
{
/// The failed checks so far: one counter per program (a function's static, so header-only works).
inline int& Failures()
{
  static int failures = 0;
  return failures;
}

/// Counts a failure and prints it. A check in a loop over pixels can fail thousands of times:
/// only the first lines are printed, Finish still gives the whole count.
inline bool Fail(const std::string& what)
{
  const int printed = 40;
  if (++Failures() <= printed)
  {
    std::fprintf(stderr, "FAILED: %s\n", what.c_str());
  }
  else if (Failures() == printed + 1)
  {
    std::fprintf(stderr, "(more failures, not printed)\n");
  }
  return false;
}

inline bool Check(bool ok, const std::string& what)
{
  return ok || Fail(what);
}

/// As Check, with the values compared printed on failure.
inline bool Check(bool ok, const std::string& what, double got, double want)
{
  if (ok)
  {
    return true;
  }
  char values[80];
  std::snprintf(values, sizeof(values), " (got %.17g, want %.17g)", got, want);
  return Fail(what + values);
}

/// |got - want| <= tol; NaN fails.
inline bool CheckNear(double got, double want, double tol, const std::string& what)
{
  return Check(std::abs(got - want) <= tol, what, got, want);
}

/// For UVR_CHECK: the message is only built when the check fails (checks run in loops).
inline bool CheckAt(bool ok, const char* condition, const char* file, int line)
{
  return ok || Fail(std::string(condition) + " (" + file + ":" + std::to_string(line) + ")");
}

/// The report and the exit code: 0 when every check passed, 1 otherwise.
inline int Finish(const char* testName)
{
  if (Failures() == 0)
  {
    std::fprintf(stderr, "%s: all checks passed\n", testName);
    return 0;
  }
  std::fprintf(stderr, "%s: %d check(s) failed\n", testName, Failures());
  return 1;
}
}

/// Checks a condition, reporting its text and place.
#define UVR_CHECK(cond) uvrtest::CheckAt((cond), #cond, __FILE__, __LINE__)

#endif
