/// @file thread_cpu_clock.h
/// @brief The CPU time of the calling thread: the clock of the planner's stage limits.
#pragma once

namespace ascent_planner {

/// CPU seconds the calling thread has run (CLOCK_THREAD_CPUTIME_ID), from an arbitrary origin.
/// Time the thread waits while the machine runs other work is not counted: a solve on a loaded
/// machine takes longer by the wall clock, and by this one only as far as the load slows the
/// thread's own work (a shared core, shared caches; docs/BENCHMARKS.md "Stage limits in CPU time").
double threadCpuSeconds();

}  // namespace ascent_planner
