// What a mill tells the firmware over the operator link besides the operator's setpoint
// (docs/protocol.md): the blade on the saw, the log as its scanner measures it at
// loading, and the setworks' plane with each START and NEXT. All of it is what a real
// mill knows of its own machine and log; none of it is the plant's load law.
#pragma once

#include <string>
#include <vector>

#include "plant_sim/scenario.hpp"

namespace bench {

// A number as the link's lines carry it: seven significant digits.
std::string link_number(double v);

// The blade's four parameters from the saw's blade. A saw without one is a mill that
// does not know its gullets, nor scans its logs: nothing; but where it scans a log all the
// same, for a pass outside one end's bark, it switches the gullet limit off, which would
// otherwise bound the feed by the firmware's own default blade, not that saw's.
std::vector<std::string> blade_settings(const plant_sim::Scenario& s);

// Whether a pass's plane lies outside one end's bark, so that it enters the wood partway
// along or leaves it before the exit end: a mill that plans such cuts plans them from a
// scan.
bool has_partial_pass(const plant_sim::LogSpec& log);

// "LOADED length entry exit", the diameters the scanner's largest at each end (an oval
// stem's height where it is taller than wide), and then for such a stem its widths across
// the planes at each end, as the scanner reads them (plant_sim/log_scan.hpp); plain "LOADED" on a
// saw without a blade sawing a log whose every pass cuts both ends.
std::string loaded_line(const plant_sim::Scenario& s);

// The scanner's stated accuracy, where the mill sends a scan: the firmware takes the
// gullets' bound on the tallest cut that accuracy allows. Its datasheet's, as the blade's
// numbers are the blade's; the errors in the scan itself stay in the plant.
std::vector<std::string> scanner_settings(const plant_sim::Scenario& s);

// "START offset" or "NEXT offset": the command and the plane's distance from the pith.
std::string pass_line(const std::string& command, double offset_cm);

}  // namespace bench
