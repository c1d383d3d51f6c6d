// Exit statuses shared by every subcommand (docs/cli_reference.md).
#pragma once

namespace usvtune::cli {

inline constexpr int kExitOk = 0;       // done; an unstable run is still a result
inline constexpr int kExitFailure = 1;  // an output could not be written, or an internal error
inline constexpr int kExitUsage = 2;    // bad command line or bad config: nothing was written
// identify: the fit failed, or the logs leave a parameter undetermined: nothing was written
inline constexpr int kExitFitFailed = 3;

}  // namespace usvtune::cli
