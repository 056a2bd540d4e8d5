#pragma once
// The speed of each CPU this process may run on, as a chain of dependent integer additions
// (one per clock cycle on the processors we measure on): a table's figures say little without
// the state of the machine that ran it, and a virtual CPU's speed can drift by a factor of two
// or more within minutes, one CPU at a time. Linux only (thread affinity); elsewhere empty.
#include <string>

namespace rb::bench {

/// "cpu0 3.30, cpu1 1.13" (dependent additions per ns, i.e. GHz where one takes a cycle), each
/// from about 10^8 additions on the CPU alone; the caller's affinity is restored.
std::string cpu_probe();

}  // namespace rb::bench
