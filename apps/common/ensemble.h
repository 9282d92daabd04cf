#pragma once
// `shatter ensemble`: one scene run many times with every `seed` key set per member, on this
// machine (a pool of child processes, one thread each) or as a Slurm job array, with one
// summary of the members' key outputs (apps/common/result_summary.h).
//
// Member k (1-based) of case c (one combination of the --vary values, the last --vary varying
// fastest) sets every key called `seed` to first_seed + (k - 1) mod members; cases share the
// seeds (common random numbers: cases differ by the varied keys, not by the draws). Its result
// is DIR/member-KKKK.h5, the same bits as `shatter run SCENE --set ... -o` with those values
// (the member runs through run_scene, as `shatter run` does). DIR/member-KKKK.status says
// "done WALL" or "failed EXIT WALL"; a member without one is run again (from its checkpoint
// where a signal or --checkpoint-every left one), so an interrupted ensemble continues where
// it stopped. DIR/ensemble.txt keeps the options that define the members; continuing with
// others is refused, naming the first that differs, except a later --end-time: then every
// finished member goes on from the checkpoint its run ended with (its first run needs
// --checkpoint-every), equal bit for bit to its single run to the later end.
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace shatter {

struct EnsembleOptions {
  std::string scene;                   // scene file
  std::vector<std::string> sets;       // KEY=VALUE for every member
  std::vector<std::string> vary;       // KEY=V1,V2,... (values split at commas)
  int members = 0;                     // per case
  uint64_t first_seed = 1;
  bool mesh_seeds = false;             // every `mesh_seed` key takes the member's seed too (--mesh-seeds)
  int jobs = 0;                        // members at once (0: the cores)
  std::string out_dir;
  double end_time = -1;                // s; negative: the scene's
  double checkpoint_every = -1;        // s, passed to each member
  bool quiet = false;
  int member = 0;                      // > 0: run only this member, here (a Slurm task, a pool child)
  bool gather = false;                 // only write the summary from the members' files
  bool slurm = false;                  // submit a job array and a gather job instead of running
  std::string partition, time_limit;   // sbatch --partition, --time (empty: the cluster's default)
  std::string self;                    // this executable, for the members and the Slurm scripts
  std::string command_line;
  const std::atomic<bool>* stop = nullptr;
};

struct EnsembleMember {
  int index = 0;                       // 1-based, over all cases
  uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> varied;  // KEY, VALUE of its case
  std::vector<std::string> sets;       // the overrides of its run: --set, the case, the seeds
  std::string result, status;          // DIR/member-KKKK.h5, .status
};

// The members, checked: the scene loads with every case's overrides, and has a `seed` key or
// a --vary (else its members would all be one run), and a `mesh_seed` key where mesh_seeds
// asks for one. Throws SceneError naming the key or the option.
std::vector<EnsembleMember> plan_ensemble(const EnsembleOptions& options);

// The first word of a member's status file: "done", "failed", or "" (not run, or stopped).
std::string member_status(const EnsembleMember& member);

// A finished member's wall seconds, from its status ("done WALL": every segment of its run;
// 0 where the status has none).
double member_wall(const EnsembleMember& member);

// A finished member's outputs kept beside its result, DIR/member-KKKK.EXTENSION
// ("summary": its summary.csv values, written as it finishes; lg-impact's "beam": its beam.csv
// row, written when a table first reads its result), read in the result's stead once it is gone. So a member's
// result can be moved or deleted (an ensemble too big to keep, a store of the tables only) and
// the tables still list it; a member that runs again removes them first.
std::string member_kept_path(const EnsembleMember& member, const std::string& extension);

// Writes a finished member's kept summary values (member_kept_path "summary") from its result;
// each member does it as it finishes, so they are there however its ensemble ends.
void keep_member_summary(const EnsembleMember& member);

// Runs the ensemble as the options say; returns the exit status (0: every member done,
// 1: some failed, 130: stopped by a signal, members' checkpoints written).
int run_ensemble(const EnsembleOptions& options);

// DIR/summary.csv and DIR/summary.json from the members' status and result files.
void write_ensemble_summary(const EnsembleOptions& options, const std::vector<EnsembleMember>& members);

// Slurm: DIR/slurm/array.sh (one member per task) and gather.sh, submitted with sbatch (the
// gather job after the array, afterany); prints the job ids. Returns the exit status.
int submit_ensemble_to_slurm(const EnsembleOptions& options, const std::vector<EnsembleMember>& members);

// The command line of this ensemble with `extra` appended, each word quoted for a shell.
std::string ensemble_command(const EnsembleOptions& options, const std::vector<std::string>& extra);
std::vector<std::string> ensemble_arguments(const EnsembleOptions& options);

}  // namespace shatter
