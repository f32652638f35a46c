// The log and the pass as the operator link gives them (docs/protocol.md): the log as the
// scanner saw it, with LOADED, and the setworks' plane through it, with START and NEXT.
// The 5 ms loop keeps them with the cycle, so that a command the cycle refuses changes
// neither, and the 40 ms loop reads them in each window for the gullet limit.
#pragma once

#include <cstddef>

#include "control/gullet_limit.hpp"
#include "firmware/cycle.hpp"

namespace firmware {

// A cycle command's numbers: LOADED's scanned log (length, entry and exit diameters, and
// optionally the widths across the planes at each end), START's and NEXT's setworks
// plane; none for the others.
struct CycleArguments {
  std::size_t count;
  float value[5];
};

// Without a scanned log or a plane the cut's height is unknown, and the gullet limit does
// not bound the feed.
struct PassGeometry {
  control::ScannedLog<float> log;  // length 0: not scanned
  float offset_cm;                 // the cutting plane's distance from the log's axis
  bool offset_known;
  float wood_from_m;  // where the plane enters the wood past the face: 0 at the face
  float air_from_m;   // where it leaves the wood before the exit end: 0 at the exit end
};

// Whether the pass has its plane through a scanned log: what the scan says of the wood
// along it then holds.
constexpr bool plane_scanned(const PassGeometry& g) {
  return g.offset_known && g.log.length_m > 0.0F;
}

// Whether the numbers can be taken: a plane must cut the scanned log at one end at least;
// it may enter the wood partway along, or leave it.
constexpr bool admits(const PassGeometry& g, CycleCommand c, const CycleArguments& a) {
  const bool plane = (c == CycleCommand::start || c == CycleCommand::next_board) && a.count == 1;
  return !plane || !(g.log.length_m > 0.0F) || control::plane_in_log(g.log, a.value[0]);
}

// After the cycle has accepted the command. A new log has no plane yet; each pass has the
// plane it was started with, or none, never the last pass's.
constexpr void adopt(PassGeometry& g, CycleCommand c, const CycleArguments& a) {
  if (c == CycleCommand::log_loaded) {
    g = PassGeometry{};
    if (a.count == 3 || a.count == 5) {
      g.log = {a.value[0], a.value[1], a.value[2], a.count == 5 ? a.value[3] : 0.0F,
               a.count == 5 ? a.value[4] : 0.0F};
    }
  } else if (c == CycleCommand::start || c == CycleCommand::next_board) {
    g.offset_known = a.count == 1;
    g.offset_cm = g.offset_known ? a.value[0] : 0.0F;
    g.wood_from_m = g.offset_known ? control::wood_from_m(g.log, g.offset_cm) : 0.0F;
    g.air_from_m = g.offset_known ? control::air_from_m(g.log, g.offset_cm) : 0.0F;
  }
}

}  // namespace firmware
