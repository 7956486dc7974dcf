#ifndef ferroslosh_tests_tests_h
#define ferroslosh_tests_tests_h

// Shared set-up of the unit tests: deallog on the screen (the test runner
// compares the screen output), fixed precision, no timing.

#include <deal.II/base/logstream.h>

#include <iomanip>
#include <iostream>

inline void
initlog(const unsigned int precision = 6)
{
  dealii::deallog.attach(std::cout, /*print_job_id=*/false);
  dealii::deallog.depth_console(0);
  dealii::deallog << std::setprecision(precision);
}

#endif
