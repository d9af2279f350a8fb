#include "fit_flags.h"

#include "cli_checks.h"

namespace mocap::tool {

void FitFlags::ApplyTo(FitOptions* options) const {
  // 0 (as given) asks for the automatic tolerance, the options' empty value.
  if (tolerance_mm) {
    options->tolerance_mm =
        *tolerance_mm > 0 ? std::optional<double>(*tolerance_mm) : std::optional<double>();
  }
  if (max_gap_s) options->max_gap_s = *max_gap_s;
}

void AddFitFlags(CLI::App* sub, FitFlags* flags, const FitFlagHelp& help) {
  sub->add_option("--tolerance-mm", flags->tolerance_mm, help.tolerance_mm)
      ->check(FiniteNonNegative());
  sub->add_option("--max-gap-s", flags->max_gap_s, help.max_gap_s)->check(FiniteNonNegative());
}

}  // namespace mocap::tool
