#include "apps/common/ensemble.h"

#include <fmt/format.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "apps/common/run_scene.h"
#include "engine/core/fnv1a.h"
#include "engine/run/simulation.h"
#include "engine/setup/scene.h"

extern char** environ;

namespace shatter {

namespace fs = std::filesystem;

namespace {

SourcePos command_line_pos() { return SourcePos{"(command line)", 0, 0}; }

struct Vary {
  std::string key;
  std::vector<std::string> values;
};

std::vector<Vary> parse_vary(const std::vector<std::string>& vary) {
  std::vector<Vary> out;
  for (const auto& v : vary) {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
      throw SceneError(command_line_pos(), "--vary", "expected KEY=V1,V2,..., got \"" + v + "\"");
    Vary x{v.substr(0, eq), {}};
    std::stringstream ss(v.substr(eq + 1));
    for (std::string item; std::getline(ss, item, ',');) x.values.push_back(item);
    out.push_back(x);
  }
  return out;
}

// Case c of the product of the --vary values (the last varying fastest).
std::vector<std::pair<std::string, std::string>> case_values(const std::vector<Vary>& vary, std::size_t c) {
  std::vector<std::pair<std::string, std::string>> out(vary.size());
  for (std::size_t i = vary.size(); i-- > 0;) {
    out[i] = {vary[i].key, vary[i].values[c % vary[i].values.size()]};
    c /= vary[i].values.size();
  }
  return out;
}

std::string member_name(int k) { return fmt::format("member-{:04d}", k); }

// The options that define the members, one per line (DIR/ensemble.txt).
std::string definition(const EnsembleOptions& o) {
  std::ifstream in(o.scene, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string scene_text = text.str();
  const uint64_t h = fnv1a(kFnv1aStart, scene_text.data(), scene_text.size());
  std::string d = fmt::format("scene {}\nscene_text_fnv1a {:016x}\nfirst_seed {}\nend_time {:.17g}\n",
                              fs::absolute(o.scene).string(), h, o.first_seed, o.end_time);
  for (const auto& s : o.sets) d += "set " + s + "\n";
  for (const auto& v : o.vary) d += "vary " + v + "\n";
  if (o.mesh_seeds) d += "mesh_seeds\n";  // only where given: an ensemble from before the option keeps its text
  return d;
}

std::vector<std::string> text_lines(const std::string& t) {
  std::vector<std::string> v;
  std::istringstream in(t);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

// The run's end: --end-time, or the scene's time.end.
double effective_end(const EnsembleOptions& o, double end_time) {
  return end_time > 0 ? end_time : load_scene_file(o.scene, o.sets).end_time;
}

// Two lines of a definition that define the same members: equal, or the scene named by two
// paths with one file name (the folder moved, or the checkout is elsewhere: the next line, the
// scene text's hash, still has to be equal).
bool same_line(const std::string& a, const std::string& b) {
  if (a == b) return true;
  const bool scenes = a.rfind("scene ", 0) == 0 && b.rfind("scene ", 0) == 0;
  return scenes && fs::path(a.substr(6)).filename() == fs::path(b.substr(6)).filename();
}

// The earlier end when `theirs` and `mine` differ in their end_time line alone and mine is
// later (an ensemble continued to a later end); a negative value otherwise.
double earlier_end(const EnsembleOptions& o, const std::vector<std::string>& theirs, const std::vector<std::string>& mine) {
  if (theirs.size() != mine.size()) return -1;
  double before = -1;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    if (same_line(theirs[i], mine[i])) continue;
    if (theirs[i].rfind("end_time ", 0) != 0 || mine[i].rfind("end_time ", 0) != 0) return -1;
    before = effective_end(o, std::stod(theirs[i].substr(9)));
  }
  return before > 0 && effective_end(o, o.end_time) > before ? before : -1;
}

// An ensemble continued to a later end: every finished member goes on from the checkpoint
// its run ended with (the continuation equals the uninterrupted run bit for bit: shatter run
// --resume), so its status is moved to DIR/member-KKKK.segments (end and wall seconds of each
// earlier segment, the end -1 for one that a signal stopped; run_member adds their wall to the
// member's). The statuses go first, the new definition after them: a stop between the two
// leaves members to rerun, never members counted done at the earlier end under the later one.
void continue_to_later_end(const EnsembleOptions& o, const std::vector<EnsembleMember>& members, double before) {
  for (const auto& m : members)
    if (member_status(m) == "done" && !fs::exists(default_checkpoint_path(m.result)))
      throw SceneError(command_line_pos(), "--end-time",
                       fmt::format("{} ended at {:g} s without a checkpoint to continue from; an ensemble continued "
                                   "to a later end needs its first run to have had --checkpoint-every",
                                   fs::path(m.result).filename().string(), before));
  for (const auto& m : members) {
    if (member_status(m) != "done") continue;
    const double wall = member_wall(m);
    std::ofstream(fs::path(m.status).replace_extension(".segments"), std::ios::app) << fmt::format("{:.17g} {:.3f}\n", before, wall);
    fs::remove(m.status);
  }
  std::fprintf(stderr, "ensemble: continuing its members from %g s to %g s\n", before, effective_end(o, o.end_time));
}

// The first run of DIR writes ensemble.txt; later ones must define the same members, or the
// same with a later end (continue_to_later_end).
void check_definition(const EnsembleOptions& o, const std::vector<EnsembleMember>& members) {
  const fs::path p = fs::path(o.out_dir) / "ensemble.txt";
  const std::string mine = definition(o);
  if (!fs::exists(p)) {
    fs::create_directories(o.out_dir);
    std::ofstream(p) << mine;
    return;
  }
  std::ifstream in(p);
  std::ostringstream theirs;
  theirs << in.rdbuf();
  if (theirs.str() == mine) return;
  const auto a = text_lines(theirs.str()), b = text_lines(mine);
  const bool moved = a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), same_line);
  const double before = moved ? -1 : earlier_end(o, a, b);
  if (moved || before > 0) {  // the definition is rewritten with this command's scene path and end
    if (before > 0) continue_to_later_end(o, members, before);
    const std::string tmp = p.string() + ".tmp";
    std::ofstream(tmp) << mine;
    fs::rename(tmp, p);
    return;
  }
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && same_line(a[i], b[i])) ++i;
  const std::string la = i < a.size() ? a[i] : "(nothing)", lb = i < b.size() ? b[i] : "(nothing)";
  throw SceneError(SourcePos{p.string(), 0, 0}, "--out-dir",
                   fmt::format("this folder holds another ensemble (it has \"{}\" where this command has \"{}\"); "
                               "continue it with its own options (or a later --end-time), or choose another --out-dir",
                               la, lb));
}

}  // namespace

std::vector<EnsembleMember> plan_ensemble(const EnsembleOptions& o) {
  if (o.members < 1) throw SceneError(command_line_pos(), "--members", "at least one member is needed");
  const std::vector<Vary> vary = parse_vary(o.vary);
  std::size_t cases = 1;
  for (const auto& v : vary) cases *= v.values.size();
  std::vector<EnsembleMember> out;
  for (std::size_t c = 0; c < cases; ++c) {
    const auto values = case_values(vary, c);
    std::vector<std::string> sets = o.sets;
    for (const auto& [k, v] : values) sets.push_back(k + "=" + v);
    const SceneSpec spec = load_scene_file(o.scene, sets);  // a bad --set or --vary fails here, named
    const std::vector<std::string> seeds = keys_named(spec.text, "seed");
    if (seeds.empty() && cases == 1)
      throw SceneError(SourcePos{o.scene, 0, 0}, "seed",
                       "the scene has no `seed` key, so every member would be the same run; give a material a "
                       "[materials.NAME.fracture.strength] table, or vary a key with --vary");
    const std::vector<std::string> meshes = o.mesh_seeds ? keys_named(spec.text, "mesh_seed") : std::vector<std::string>{};
    if (o.mesh_seeds && meshes.empty())
      throw SceneError(SourcePos{o.scene, 0, 0}, "--mesh-seeds",
                       "the scene has no `mesh_seed` key, so the members' meshes would not differ; give the bodies "
                       "whose mesh should vary a `mesh_seed` (docs/reference.md, `mesh_seed`)");
    for (int i = 0; i < o.members; ++i) {
      EnsembleMember m;
      m.index = static_cast<int>(c) * o.members + i + 1;
      m.seed = o.first_seed + static_cast<uint64_t>(i);
      m.varied = values;
      m.sets = sets;
      for (const auto& key : seeds) m.sets.push_back(fmt::format("{}={}", key, m.seed));
      for (const auto& key : meshes) m.sets.push_back(fmt::format("{}={}", key, m.seed));
      m.result = (fs::path(o.out_dir) / (member_name(m.index) + ".h5")).string();
      m.status = (fs::path(o.out_dir) / (member_name(m.index) + ".status")).string();
      out.push_back(std::move(m));
    }
  }
  return out;
}

std::vector<std::string> ensemble_arguments(const EnsembleOptions& o) {
  std::vector<std::string> a = {"ensemble", fs::absolute(o.scene).string(), "--members", std::to_string(o.members),
                                "--first-seed", std::to_string(o.first_seed), "--out-dir", fs::absolute(o.out_dir).string()};
  if (o.mesh_seeds) a.push_back("--mesh-seeds");
  if (o.end_time > 0) a.insert(a.end(), {"--end-time", fmt::format("{:.17g}", o.end_time)});
  if (o.checkpoint_every > 0) a.insert(a.end(), {"--checkpoint-every", fmt::format("{:.17g}", o.checkpoint_every)});
  for (const auto& s : o.sets) a.insert(a.end(), {"--set", s});
  for (const auto& v : o.vary) a.insert(a.end(), {"--vary", v});
  return a;
}

std::string ensemble_command(const EnsembleOptions& o, const std::vector<std::string>& extra) {
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return q + "'";
  };
  std::string cmd = quote(o.self);
  for (const auto& w : ensemble_arguments(o)) cmd += " " + quote(w);
  for (const auto& w : extra) cmd += " " + quote(w);
  return cmd;
}

std::string member_status(const EnsembleMember& m) {
  std::ifstream in(m.status);
  std::string word;
  in >> word;
  return word;
}

double member_wall(const EnsembleMember& m) {
  std::ifstream in(m.status);
  std::string word;
  double wall = 0;
  in >> word >> wall;
  return wall;
}

std::string member_kept_path(const EnsembleMember& m, const std::string& extension) {
  return fs::path(m.result).replace_extension("." + extension).string();
}

namespace {

void write_status(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::ofstream(tmp) << text << "\n";
  fs::rename(tmp, path);
}

// One member, here: its run as `shatter run` does it (continuing its checkpoint if one is
// left), and its status file. Returns the member's exit status.
int run_member(const EnsembleOptions& o, const EnsembleMember& m) {
  if (member_status(m) == "done") return 0;
  for (const char* kept : {"summary", "beam"}) fs::remove(member_kept_path(m, kept));
  SceneRun rq;
  rq.scene = o.scene;
  rq.sets = m.sets;
  rq.out = m.result;
  rq.threads = 1;
  rq.end_time = o.end_time;
  rq.quiet = true;
  rq.command_line = o.command_line;
  rq.checkpoint_every = o.checkpoint_every;
  rq.stop = o.stop;
  const std::string cp = default_checkpoint_path(m.result);
  if (fs::exists(cp) && fs::exists(m.result)) rq.resume = cp;
  const auto t0 = std::chrono::steady_clock::now();
  int status = 1;
  std::string why;
  try {
    status = run_scene(rq).status;
  } catch (const SceneError& e) {
    status = 2, why = e.what();
  } catch (const std::exception& e) {
    status = 1, why = e.what();
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fs::path segments_path = fs::path(m.status).replace_extension(".segments");
  if (status == 130) {  // stopped: its checkpoint continues it, and its wall so far counts in the member's
    std::ofstream(segments_path, std::ios::app) << fmt::format("-1 {:.3f}\n", wall);
    return status;
  }
  std::ifstream segments(segments_path);
  for (double end = 0, earlier = 0; segments >> end >> earlier;) wall += earlier;  // continued to a later end
  try {
    if (status == 0) keep_member_summary(m);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: its summary values were not kept: %s\n", fs::path(m.result).filename().c_str(), e.what());
  }
  write_status(m.status, status == 0 ? fmt::format("done {:.3f}", wall) : fmt::format("failed {} {:.3f} {}", status, wall, why));
  if (status != 0) std::fprintf(stderr, "%s failed (exit %d): %s\n", fs::path(m.result).filename().c_str(), status, why.c_str());
  return status;
}

struct Pool {
  std::map<pid_t, int> running;        // pid -> member index
  std::map<int, std::chrono::steady_clock::time_point> started;
  int done = 0, failed = 0, total = 0;
  int finished_here = 0;               // done in this invocation
  double wall_done = 0;                // their member-seconds in this invocation
  // The ETA's sample: every member done, here or before, at the wall its status gives (all its
  // segments), so that a continued ensemble's first members, which finish only their last
  // segment here, do not make the others look short.
  int eta_members = 0;
  double eta_wall = 0;
  void count_for_eta(const EnsembleMember& m) {
    ++eta_members;
    eta_wall += member_wall(m);
  }
  double cpu = 0;                      // CPU seconds (user + system) of every member process reaped here
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
};

// How busy the pool kept the machine: its members' CPU seconds over the pool's wall time
// times the cores (DIR/pool.json, one line per invocation that started a member, finished or
// stopped; issue 32: at least 95 %). An invocation that found every member finished ran no pool
// and writes no line.
void write_pool_use(const EnsembleOptions& o, const Pool& p, int jobs) {
  if (p.started.empty()) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - p.t0).count();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::ofstream out(fs::path(o.out_dir) / "pool.json", std::ios::app);
  out << fmt::format("{{\"jobs\": {}, \"cores\": {}, \"members_run\": {}, \"elapsed_seconds\": {:.3f}, "
                     "\"member_wall_seconds\": {:.3f}, \"member_cpu_seconds\": {:.3f}, \"busy\": {:.4f}}}\n",
                     jobs, cores, p.finished_here, elapsed, p.wall_done, p.cpu, elapsed > 0 ? p.cpu / (elapsed * cores) : 0.0);
  if (!o.quiet)
    std::fprintf(stderr, "pool: members used %.0f CPU seconds over %.0f s on %u cores: %.1f %% busy\n", p.cpu, elapsed,
                 cores, elapsed > 0 ? 100 * p.cpu / (elapsed * cores) : 0.0);
}

pid_t spawn_member(const EnsembleOptions& o, int k) {
  std::vector<std::string> args = ensemble_arguments(o);
  args.insert(args.begin(), o.self);
  args.insert(args.end(), {"--member", std::to_string(k), "--quiet"});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The member's stdout and stderr go to DIR/member-KKKK.out (its log is beside its result).
  const std::string out = (fs::path(o.out_dir) / (member_name(k) + ".out")).string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  // The member starts with SIGINT and SIGTERM blocked and unblocks them once its handler is in
  // place (apps/shatter/main.cpp), so a signal forwarded at once stops it with a checkpoint
  // instead of killing it.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGINT);
  sigaddset(&mask, SIGTERM);
  posix_spawnattr_setsigmask(&attr, &mask);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, o.self.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start a member process " + o.self);
  return pid;
}

std::string minutes(double s) {
  return s < 90 ? fmt::format("{:.0f} s", s) : s < 5400 ? fmt::format("{:.1f} min", s / 60) : fmt::format("{:.1f} h", s / 3600);
}

void print_progress(const Pool& p, std::size_t pending, int jobs, bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - p.t0).count();
  std::string eta = "ETA after the first member";
  if (p.eta_members > 0) {
    const double per = p.eta_wall / p.eta_members;
    eta = "ETA " + minutes(per * (static_cast<double>(pending) + 0.5 * static_cast<double>(p.running.size())) / jobs);
  }
  std::fprintf(stderr, "%sensemble: %d/%d done, %zu running, %d failed, %zu waiting; %s elapsed, %s%s",
               isatty(2) ? "\r" : "", p.done, p.total, p.running.size(), p.failed, pending, minutes(elapsed).c_str(),
               final ? "finished" : eta.c_str(), isatty(2) && !final ? "   " : "\n");
}

// A member process ended: count it by the status file it left (none: stopped, or killed).
void reap(const EnsembleOptions& o, const std::vector<EnsembleMember>& members, Pool& p, pid_t pid, int ws, bool stopping) {
  const int k = p.running[pid];
  p.running.erase(pid);
  const int code = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
  const std::string s = member_status(members[k - 1]);
  if (s == "done" || s == "failed") {
    ++(s == "done" ? p.done : p.failed);
    ++p.finished_here;
    p.wall_done += std::chrono::duration<double>(std::chrono::steady_clock::now() - p.started[k]).count();
  }
  if (s == "done") p.count_for_eta(members[k - 1]);
  if (s == "failed") {
    std::ifstream in(members[k - 1].status);
    std::string line;
    std::getline(in, line);
    std::fprintf(stderr, "%s%s %s (its output: %s.out)\n", isatty(2) ? "\n" : "", member_name(k).c_str(), line.c_str(),
                 (fs::path(o.out_dir) / member_name(k)).c_str());
  } else if (s != "done" && code != 130 && !stopping) {  // died without a word (killed): say so, it runs again next time
    std::fprintf(stderr, "\n%s ended by exit status %d without a status; it runs again when the ensemble continues\n",
                 member_name(k).c_str(), code);
  }
}

// The local pool: up to `jobs` member processes at once; a signal stops every member (each
// writes its checkpoint) and returns 130.
int run_pool(const EnsembleOptions& o, const std::vector<EnsembleMember>& members) {
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  Pool p;
  p.total = static_cast<int>(members.size());
  std::vector<int> pending;
  for (const auto& m : members) {
    const std::string s = member_status(m);
    if (s == "done") {
      ++p.done;
      p.count_for_eta(m);
    } else if (s == "failed") {
      ++p.failed;
    } else {
      pending.push_back(m.index);
    }
  }
  std::size_t next = 0;
  bool stopping = false;
  auto last = std::chrono::steady_clock::now() - std::chrono::hours(1);
  while (!p.running.empty() || (next < pending.size() && !stopping)) {
    if (o.stop && o.stop->load() && !stopping) {
      stopping = true;
      for (const auto& [pid, k] : p.running) kill(pid, SIGTERM);
    }
    while (!stopping && next < pending.size() && static_cast<int>(p.running.size()) < jobs) {
      const int k = pending[next++];
      p.running[spawn_member(o, k)] = k;
      p.started[k] = std::chrono::steady_clock::now();
    }
    int ws = 0;
    struct rusage ru {};
    const pid_t pid = wait4(-1, &ws, WNOHANG, &ru);
    if (pid > 0) p.cpu += ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
    if (pid > 0 && p.running.count(pid)) {
      reap(o, members, p, pid, ws, stopping);
      last -= std::chrono::hours(1);
      continue;
    }
    if (!o.quiet && std::chrono::steady_clock::now() - last > std::chrono::seconds(isatty(2) ? 2 : 60)) {
      print_progress(p, pending.size() - next, jobs, false);
      last = std::chrono::steady_clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!o.quiet) print_progress(p, pending.size() - next, jobs, true);
  write_pool_use(o, p, jobs);
  if (stopping) return 130;
  return p.failed ? 1 : 0;
}

}  // namespace

int run_ensemble(const EnsembleOptions& o) {
  const std::vector<EnsembleMember> members = plan_ensemble(o);
  if (o.member > 0) {
    if (o.member > static_cast<int>(members.size()))
      throw SceneError(command_line_pos(), "--member", fmt::format("the ensemble has {} members", members.size()));
    return run_member(o, members[o.member - 1]);
  }
  check_definition(o, members);
  if (o.gather) {
    write_ensemble_summary(o, members);
    return 0;
  }
  if (o.slurm) return submit_ensemble_to_slurm(o, members);
  const int status = run_pool(o, members);
  write_ensemble_summary(o, members);
  if (!o.quiet) {
    std::fprintf(stderr, "summary: %s, %s\n", (fs::path(o.out_dir) / "summary.csv").c_str(),
                 (fs::path(o.out_dir) / "summary.json").c_str());
    if (status == 130) std::fprintf(stderr, "stopped; continue with: %s\n", ensemble_command(o, {}).c_str());
  }
  return status;
}

}  // namespace shatter
