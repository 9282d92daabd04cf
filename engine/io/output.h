#pragma once
// Result output: the HDF5 layout of design.md section 6 and an XDMF file beside it that
// ParaView opens as a temporal collection. Called from the main thread only; the series
// rows are buffered and appended at each flush, so a crash loses at most one flush
// interval, and the file on disk is readable up to its last flush.
#include <limits>
#include <string>
#include <vector>

#include "engine/io/hdf5_file.h"
#include "engine/core/step.h"
#include "engine/core/world.h"
#include "systems/sensors/sensors.h"

namespace shatter {

struct RunMeta {
  std::string command_line;
  int threads = 1;
  std::string start_time;     // ISO 8601, UTC
};

class ResultWriter {
 public:
  ResultWriter(const World& world, const std::string& path, const RunMeta& meta);
  // Continue a result file from a checkpoint: series and events cut back to their extent
  // at the checkpoint, later frames removed, then appended to as if never interrupted.
  ResultWriter(const World& world, const std::string& path, uint64_t series_samples, uint64_t frames);
  uint64_t samples_written() const { return samples_written_; }
  void sample(const Model& model, const State& state, const StepInfo& step);
  void frame(const Model& model, const State& state, double t);
  void flush(const State& state);
  // `released_at`: where time.stop ended the run (s; NaN: it ran to its end or was stopped),
  // written as /meta's attribute released_at.
  void close(const State& state, uint64_t steps, double wall_seconds,
             double released_at = std::numeric_limits<double>::quiet_NaN());
  std::size_t frames() const { return frame_times_.size(); }
  static std::string xdmf_path(const std::string& h5_path);

 private:
  void write_xdmf() const;
  void set_columns(const Model& model);

  std::string path_;
  H5File file_;
  std::vector<SeriesColumn> columns_;
  std::vector<std::vector<double>> pending_;   // one buffer per column
  std::vector<double> frame_times_;
  std::vector<std::string> fields_;
  std::size_t n_nodes_ = 0, n_tri_ = 0, n_joints_ = 0;
  std::size_t events_written_ = 0, tears_written_ = 0;
  uint64_t samples_written_ = 0;
  bool has_tearing_ = false, has_mr_ = false, has_contact_ = false, has_gravity_ = false;
};

}  // namespace shatter
