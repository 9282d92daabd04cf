#pragma once
// lg-impact --members N: the beam as a probability. For one make-up, an ensemble (shatter
// ensemble, apps/common/ensemble.h) of scenes/lg-beam/<MAKEUP>-weibull.toml (surface flaw
// strengths drawn per member), then the beam analysis of every finished member, in
// DIR/<MAKEUP>-ensemble/: beam.csv (one row per member: which ply broke first and when, the
// first contact episode and the contact duration, the peak force, fragments per ply) and
// beam.json (the probability that the bottom ply breaks first with its 95 % Wilson interval,
// and per quantity n, mean, standard deviation, 95 % t interval of the mean, quartiles).
#include <atomic>
#include <string>
#include <vector>

#include "apps/common/ensemble.h"
#include "apps/common/stats.h"

namespace shatter::lg {

struct BeamEnsemble {
  std::string makeup;
  // scene: <MAKEUP>-weibull.toml; out_dir: DIR/<MAKEUP>-ensemble; sets: the fine-zone sizes
  // and the user's --set; self: the shatter executable the members run.
  EnsembleOptions ensemble;
  // Run nothing: beam.csv and beam.json from the members done so far (an ensemble still
  // running, or stopped, looked at); the others are listed with their status.
  bool analyse_only = false;
};

// Runs (or continues) the ensemble and writes beam.csv and beam.json; returns the exit status
// (0, 1 some member failed, 130 stopped by a signal: continue with the same command).
int run_beam_ensemble(const BeamEnsemble& e);

}  // namespace shatter::lg
