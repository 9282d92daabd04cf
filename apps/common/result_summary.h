#pragma once
// The key outputs of one result file, as an ensemble's summary lists them: the peak force of
// each probe, the first break time of each body that cracks, the broken-joint length, and
// the energy balance error.
#include <string>
#include <utility>
#include <vector>

namespace shatter {

struct ResultSummary {
  std::vector<std::pair<std::string, double>> values;  // column name -> value (NaN: none)
};

// Columns: peak_force_PROBE (N/m, the largest |F| over the samples), first_break_BODY (s, NaN
// where the body never broke; bodies with crack joints only), broken_length (m, the reference
// length of every broken joint), energy_error (the largest |balance error| over the samples
// over the largest of E_kin(0) + W_ext, 1); released_at (s, where time.stop ended the run; only
// for a result that time.stop ended, so a member that ran to the end has none).
ResultSummary summarise_result(const std::string& path);

}  // namespace shatter
