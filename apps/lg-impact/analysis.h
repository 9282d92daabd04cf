#pragma once
// The seed's outputs from one beam result (HDF5): impact force history and contact duration,
// peak stress and acceleration at the reference points, first arrivals and the wave speeds
// between them, first break time of each ply, energy balance. Pure functions of the series,
// so each has a unit test with a known answer.
#include <cstdint>
#include <string>
#include <vector>

namespace shatter::lg {

constexpr double kNaN = __builtin_nan("");

// First time t >= t_from at which |v - v[0]| reaches `threshold`, interpolated linearly
// between samples; NaN when it never does.
double first_crossing(const std::vector<double>& t, const std::vector<double>& v, double threshold, double t_from = 0);

// An arrival: first_crossing from t_from on, but NaN where |v - v[0]| is already at or above
// the threshold at the first sample from t_from on (the point moves before any front can
// reach it, as where a prestressed beam is not fully at rest: no arrival can be picked).
double arrival_from(const std::vector<double>& t, const std::vector<double>& v, double threshold, double t_from);

// Arrival pick: arrival_from at `fraction` of the largest |v - v[0]| over
// [t_from, t_window]. NaN when the signal is flat there.
double arrival_time(const std::vector<double>& t, const std::vector<double>& v, double fraction, double t_from,
                    double t_window);

// The first arrivals of one front at points in the order it reaches them, from |a| (one
// signal per point, empty: none). One threshold for all: `level` times `peak` (the largest
// |a| of all points in the window), from t_from on. Where the points already move before
// t_from (a prestressed beam not fully at rest), the lowest level is raised by decades until
// it stands ten times above the largest |a - a(0)| up to t_from, and further while a point
// has no pick or the picks are out of the points' order, up to `max_level`.
struct FrontPick {
  std::vector<double> arrival;  // per point, s (NaN: none)
  double level = kNaN;          // the level used, of the peak (NaN: no level up to max_level gave a pick)
  double before = 0;            // the largest |a - a(0)| up to t_from, of the peak
};
FrontPick pick_front(const std::vector<double>& t, const std::vector<std::vector<double>>& accel, double peak,
                     double t_from, double level, double max_level = 1e-3);

// The first clear extremum of v from t_from on, within t_window: the first local maximum of |v|
// (a peak or a trough of v) that reaches `fraction` of the largest |v| over [t_from, t_window],
// as the seed reads the initial response of an acceleration (its Fig. 10). NaN when v is flat.
double first_clear_extremum(const std::vector<double>& t, const std::vector<double>& v, double fraction,
                            double t_from, double t_window);

struct ContactSummary {
  double peak = 0, t_peak = kNaN;   // largest force magnitude (N/m) and when
  double first = kNaN;              // first sample with a force
  double last = kNaN;               // last sample above `fraction` of the peak
  double duration = kNaN;           // last - first
  bool at_end = false;              // still above the fraction at the last sample
  // The first contact episode: it ends where the force stays below the fraction for at least
  // `gap` (the seed's "drops to zero"); a later re-contact (rebound) is a new episode.
  double first_episode_end = kNaN, first_episode = kNaN;
  int episodes = 0;
  // The largest force over every step (the series' probes/impact/peak, results since
  // 2026-12-25; NaN before) and the sample whose interval holds it: `peak` is only the largest
  // sample, up to 5 % lower on the beam (README, "The ensembles v10").
  double largest = kNaN, t_largest = kNaN;
};
ContactSummary contact_summary(const std::vector<double>& t, const std::vector<double>& force, double fraction,
                               double gap = 2e-4);
// c.largest and c.t_largest from a probe's peak series (NaN entries, samples from before the
// series had the column, left out).
void largest_force(const std::vector<double>& t, const std::vector<double>& peak, ContactSummary& c);

// The force history measured as the seed measures it (issue 29), from the impactor's force
// against everything it touches:
// - the contact lasts from the first force to where the force drops to zero for good (its
//   last nonzero sample);
// - the first full peak is the largest value of the force averaged over `window` (centred, the
//   window cut at the ends), which the local contact spike of a few microseconds does not
//   reach;
// - the plateau is the median of that averaged force after the full peak, up to the end of
//   contact, over the samples in contact only (raw force > 0; the gaps of zero force do not
//   count), and its fraction of the full peak.
struct SeedForce {
  double first = kNaN, zero_for_good = kNaN, duration = kNaN;  // s
  double full_peak = kNaN, t_full_peak = kNaN;                 // N/m, s
  double plateau = kNaN, plateau_fraction = kNaN;              // N/m, -
};
SeedForce seed_force(const std::vector<double>& t, const std::vector<double>& force, double window = 1e-4);

// v averaged over `window` seconds centred on each sample (uniform samples; the window cut at
// the ends of the series).
std::vector<double> moving_average(const std::vector<double>& t, const std::vector<double>& v, double window);

struct Extreme {
  double value = kNaN, time = kNaN;
};
Extreme max_of(const std::vector<double>& t, const std::vector<double>& v);        // largest value
Extreme max_abs_of(const std::vector<double>& t, const std::vector<double>& v);    // largest |value|

struct ReferencePoint {
  std::string name;
  double x = 0, y = 0;
  Extreme max_principal_stress, acceleration;   // |a| for the acceleration
  double arrival_acceleration = kNaN, arrival_stress = kNaN;  // s, from t = 0
  double response_acceleration = kNaN;          // s: first_clear_extremum of a_y (the seed's reading)
};

// Fragments of one glass ply at the last frame: their count and the distribution of their
// sizes, the square root of the fragment's area (mm), in octave bins.
struct PlyFragments {
  std::string body;
  std::size_t count = 0;
  double largest = 0, median = 0;               // sizes, mm
  static constexpr int kBins = 8;               // < 0.5, 0.5-1, 1-2, 2-4, 4-8, 8-16, 16-32, >= 32 mm
  std::size_t histogram[kBins] = {};
};
PlyFragments ply_fragments(const std::vector<double>& area_mm2, const std::vector<double>& fragment,
                           const std::vector<double>& body, uint32_t which, const std::string& name);

struct BeamReport {
  std::string makeup, result;
  std::size_t samples = 0;
  double end_time = 0;
  // Where the scene's time.stop ended the run (its probe had no force for time.stop.zero_for):
  // later contact episodes are not simulated, so the contact ends "for good" only up to here.
  double released_at = kNaN;
  ContactSummary contact;
  SeedForce seed;                               // from the impactor_total probe (else impact)
  std::vector<ReferencePoint> points;
  // Wave speeds between consecutive reference points from the arrival picks (m/s).
  std::vector<std::string> speed_names;
  std::vector<double> speed_acceleration, speed_stress;
  // The same from the lag between the first clear extrema of a_y (the seed's Fig. 10 reading);
  // the picks above measure the first arrival, the damped precursor ahead of that response.
  std::vector<double> speed_response;
  // The P-front speeds of the same beam without damping (lg-impact --undamped-speeds: a short
  // run at a coarse fine zone), from the same picks: what the damped precursor is ahead of.
  std::vector<double> speed_undamped;
  double undamped_fine = 0, undamped_end = 0;   // its fine-zone size and end time
  double front_level = kNaN, front_before = 0;  // FrontPick's level and motion before contact
  // The P-front speeds picked at each decade from accel_fraction to 1e-3 alone (NaN where that
  // level is under the motion before contact or gives no ordered picks): the damped front
  // spreads, so its speed depends on the level, and runs compare at the same one.
  std::vector<double> level;
  std::vector<std::vector<double>> level_speed;
  std::vector<std::string> bodies;
  std::vector<double> first_break;              // per body, s (NaN: never)
  double balance_error_max = 0;                 // max |balance error| / max(input energy)
  double input_energy = 0;                      // E_kin(0) + max external work, J/m
  std::size_t broken_joints = 0, dead_elements = 0;
  bool finite = true;                           // every series finite
  std::vector<PlyFragments> fragments;          // the glass plies ("top", "bottom")
  // Selective mass scaling of the run (engine/setup/mass_scaling.h; stable_step 0: none).
  double mass_scaling_step = 0, mass_scaling_added = 0, mass_scaling_total = 0;
  std::size_t mass_scaling_triangles = 0;
  // Run facts, filled by the app.
  double dt = 0, wall_seconds = 0, fine_size = 0, impactor_mass = 0;
  uint64_t steps = 0;
  std::size_t triangles = 0;
  int threads = 1;
};

struct PointSpec {
  std::string name;
  double x = 0, y = 0;
};

// Arrival picks, both from the first contact on, within the seed's window (0.3 ms):
// - the first arrival (P front) from |a|: one threshold for every point, `accel_fraction` of
//   the largest |a| of all points in the window (the front is 4-5 orders of magnitude below
//   the flexural response that follows, so its pick sits near the floor; 1e-6 of the peak is
//   still 1e5 times the round-off level before contact), raised by decades above the motion
//   before contact (pick_front);
// - the initial response as the seed reads it from its stress curves: `stress_fraction` of
//   each point's own largest max principal stress in the window.
BeamReport analyse(const std::string& result, const std::string& makeup, const std::vector<PointSpec>& points,
                   double accel_fraction = 1e-6, double stress_fraction = 0.05, double window = 3.0e-4);

std::string to_json(const BeamReport& r);
// t, |F|, |F|/peak, F_x, F_y
void write_force_csv(const std::string& result, const std::string& csv);

}  // namespace shatter::lg
