// Error codes of the operator link (docs/protocol.md). Stable: tools match on them.
#pragma once

namespace firmware {

inline constexpr int kErrUnknownCommand = 1;
inline constexpr int kErrBadNumber = 2;
inline constexpr int kErrOutOfRange = 3;
inline constexpr int kErrLineTooLong = 4;
inline constexpr int kErrWrongState = 5;
inline constexpr int kErrSyntax = 6;
inline constexpr int kErrBinary = 7;
inline constexpr int kErrUnknownParameter = 8;
inline constexpr int kErrStorage = 9;
inline constexpr int kErrBusy = 10;
inline constexpr int kErrFaultsLatched = 11;
inline constexpr int kErrLogNotLoaded = 12;
inline constexpr int kErrInconsistent = 13;

}  // namespace firmware
