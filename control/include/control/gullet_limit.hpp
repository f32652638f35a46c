// The gullet limit (docs/firmware.md, "The gullet limit"). Each tooth carries the wood it
// cuts, its bite times the cut's height, out of the kerf in its gullet; filled past a
// share of the gullet's area the sawdust spills into the kerf and the blade wanders. So
//   bite x height <= fill x gullet area,   bite = feed x pitch / blade speed,
// and the feed the blade can carry falls as the cut gets taller. The heights come from
// the log as the scanner saw it and the setworks' plane through it.
#pragma once

#include "control/numeric.hpp"

namespace control {

template <Real Scalar>
struct Blade {
  Scalar pitch_mm;
  Scalar gullet_area_mm2;
  Scalar speed_m_s;  // at the saw motor's rated load
  Scalar fill;       // of the gullet's area that the bite may take; 0: no limit
};

// The fastest feed [m/s] whose bite fills `fill` of the gullet in a cut `height_cm` tall.
// Zero when there is no limit: the fill is 0, or the height is unknown (not positive).
// A NaN is tested by its bits first: an ordered comparison with one raises the invalid
// exception, which the host-asan tests trap.
template <Real Scalar>
constexpr Scalar gullet_feed_m_s(const Blade<Scalar>& b, Scalar height_cm) {
  if (!is_finite(b.fill) || !is_finite(height_cm) || !is_finite(b.pitch_mm) ||
      !(b.fill > Scalar{0}) || !(height_cm > Scalar{0}) || !(b.pitch_mm > Scalar{0})) {
    return Scalar{0};
  }
  constexpr Scalar kMmPerCm = 10;
  const Scalar bite_mm = b.fill * b.gullet_area_mm2 / (height_cm * kMmPerCm);
  return bite_mm / b.pitch_mm * b.speed_m_s;
}

// The log as a scanner gives it: its length and its largest diameters at the end the
// blade enters and the end it leaves, and optionally its widths across the planes there;
// taken as a cone of oval sections between them, as tall as the largest diameter and as
// wide as the width. Length 0: not scanned. The largest diameter makes an oval section's
// chord come out no shorter than it is, so the limit errs towards the slower feed; the
// width places the planes, which the setworks sets across it.
template <Real Scalar>
struct ScannedLog {
  Scalar length_m;
  Scalar entry_diameter_cm;
  Scalar exit_diameter_cm;
  // The widths across the setworks' travel, along which the planes' offsets run: an oval
  // stem is narrower that way than its largest diameter where it lies taller than wide.
  // 0: as the diameter (a round log, or a scanner that gives one diameter an end).
  Scalar entry_width_cm;
  Scalar exit_width_cm;
};

// The chord a plane `offset_cm` from the axis cuts through an oval section `width_cm`
// wide across the planes and `height_cm` tall along them: 0 if it misses.
template <Real Scalar>
constexpr Scalar section_chord_cm(Scalar height_cm, Scalar width_cm, Scalar offset_cm) {
  const Scalar u = Scalar{2} * offset_cm / width_cm;
  const Scalar square = Scalar{1} - u * u;
  return width_cm > Scalar{0} && square > Scalar{0} ? height_cm * sqrt(square) : Scalar{0};
}

// The same through a round section.
template <Real Scalar>
constexpr Scalar chord_cm(Scalar diameter_cm, Scalar offset_cm) {
  return section_chord_cm(diameter_cm, diameter_cm, offset_cm);
}

template <Real Scalar>
constexpr Scalar scanned_diameter_cm(const ScannedLog<Scalar>& log, Scalar x_m) {
  const Scalar at = clamp(x_m, Scalar{0}, log.length_m) / log.length_m;
  return log.entry_diameter_cm + (log.exit_diameter_cm - log.entry_diameter_cm) * at;
}

template <Real Scalar>
constexpr Scalar entry_width_cm(const ScannedLog<Scalar>& log) {
  return log.entry_width_cm > Scalar{0} ? log.entry_width_cm : log.entry_diameter_cm;
}

template <Real Scalar>
constexpr Scalar exit_width_cm(const ScannedLog<Scalar>& log) {
  return log.exit_width_cm > Scalar{0} ? log.exit_width_cm : log.exit_diameter_cm;
}

template <Real Scalar>
constexpr Scalar scanned_width_cm(const ScannedLog<Scalar>& log, Scalar x_m) {
  const Scalar at = clamp(x_m, Scalar{0}, log.length_m) / log.length_m;
  return entry_width_cm(log) + (exit_width_cm(log) - entry_width_cm(log)) * at;
}

template <Real Scalar>
constexpr Scalar scanned_chord_cm(const ScannedLog<Scalar>& log, Scalar x_m, Scalar offset_cm) {
  return section_chord_cm(scanned_diameter_cm(log, x_m), scanned_width_cm(log, x_m), offset_cm);
}

// The largest log a scan allows when each of its readings may be `tolerance_cm` under
// the stem: every diameter and width that much larger (a width not given follows its
// diameter). A taller, wider cone cuts a taller chord in every plane, so a gullet limit
// on it holds for any log within the scanner's accuracy.
template <Real Scalar>
constexpr ScannedLog<Scalar> largest_within(const ScannedLog<Scalar>& log, Scalar tolerance_cm) {
  const Scalar t = is_finite(tolerance_cm) && tolerance_cm > Scalar{0} ? tolerance_cm : Scalar{0};
  const auto grown = [t](Scalar width_cm) {
    return width_cm > Scalar{0} ? width_cm + t : width_cm;
  };
  return {log.length_m, log.entry_diameter_cm + t, log.exit_diameter_cm + t,
          grown(log.entry_width_cm), grown(log.exit_width_cm)};
}

// The tallest cut of the plane `offset_cm` from the axis over [from_m, to_m] of the log:
// the chord grows with the diameter and the width, which are linear along the log and
// taper the same way on a stem, so the tallest is at one end of the span. Zero when the
// log is not scanned.
template <Real Scalar>
constexpr Scalar tallest_cut_cm(const ScannedLog<Scalar>& log, Scalar offset_cm, Scalar from_m,
                                Scalar to_m) {
  if (!(log.length_m > Scalar{0})) {
    return Scalar{0};
  }
  return max(scanned_chord_cm(log, from_m, offset_cm), scanned_chord_cm(log, to_m, offset_cm));
}

// Whether the plane cuts the scanned cone at one of its ends at least. It may enter the
// log partway along, where the log is wider than at its entry end (a tapered log's
// opening cuts): the blade then runs in air to where the wood starts (wood_from_m). Or it
// may leave the wood before the exit end, where the log narrows towards it (air_from_m):
// the board is through when the blade reaches the air. One that misses both ends misses
// the cone.
template <Real Scalar>
constexpr bool plane_in_log(const ScannedLog<Scalar>& log, Scalar offset_cm) {
  const Scalar wider = max(entry_width_cm(log), exit_width_cm(log));
  return is_finite(offset_cm) && abs(offset_cm) < wider / Scalar{2};
}

// Where along the scanned log its half-width across the planes is `half_cm`, which lies
// between its ends'.
template <Real Scalar>
constexpr Scalar cone_radius_at_m(const ScannedLog<Scalar>& log, Scalar half_cm) {
  const Scalar entry_r = entry_width_cm(log) / Scalar{2};
  const Scalar exit_r = exit_width_cm(log) / Scalar{2};
  return log.length_m * (half_cm - entry_r) / (exit_r - entry_r);
}

// How far along the log the plane enters the wood: 0 where it cuts the entry end, else
// where the cone's radius reaches the plane. Zero for an unscanned log or a plane that
// misses the cone (plane_in_log says which), which the cycle then takes as wood from the
// face on.
template <Real Scalar>
constexpr Scalar wood_from_m(const ScannedLog<Scalar>& log, Scalar offset_cm) {
  if (!(log.length_m > Scalar{0}) || !plane_in_log(log, offset_cm) ||
      abs(offset_cm) < entry_width_cm(log) / Scalar{2}) {
    return Scalar{0};
  }
  return cone_radius_at_m(log, abs(offset_cm));
}

// How far along the log the plane leaves the wood before the exit end: where the cone's
// radius falls to the plane. Zero where it cuts the exit end, for an unscanned log and
// for a plane that misses the cone: the cut then runs to the tail.
template <Real Scalar>
constexpr Scalar air_from_m(const ScannedLog<Scalar>& log, Scalar offset_cm) {
  if (!(log.length_m > Scalar{0}) || !plane_in_log(log, offset_cm) ||
      abs(offset_cm) < exit_width_cm(log) / Scalar{2}) {
    return Scalar{0};
  }
  return cone_radius_at_m(log, abs(offset_cm));
}

}  // namespace control
