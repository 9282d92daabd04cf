// `shatter ensemble` through the real binary: members equal their single runs bitwise, an
// interrupted ensemble continues without rerunning finished members, a failed member is
// reported while the others finish, and bad input names its key.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <spdlog/fmt/fmt.h>

#include "engine/io/hdf5_file.h"
#include "tests/builders.h"

extern char** environ;

namespace shatter {
namespace {

namespace fs = std::filesystem;

const std::string kScene = std::string(SHATTER_SOURCE_DIR) + "/scenes/examples/weibull-bar.toml";

// CPU seconds (user and system) of this process's finished children so far.
double children_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int run_cli(const std::string& args) {
  const int status = std::system((std::string(SHATTER_BINARY) + " " + args + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every dataset outside /meta, byte for byte.
void expect_same_results(const std::string& a, const std::string& b) {
  H5File fa = H5File::open_read(a), fb = H5File::open_read(b);
  const auto names = list_datasets(fa);
  ASSERT_EQ(names, list_datasets(fb));
  std::size_t compared = 0;
  for (const auto& d : names)
    if (d.rfind("/meta", 0) != 0) {
      EXPECT_TRUE(read_raw(fa, d) == read_raw(fb, d)) << d << " differs between " << a << " and " << b;
      ++compared;
    }
  EXPECT_GT(compared, 10u);
}

// Two blocks collide and fly apart; time.stop ends each run 10 us after the probe's last force.
constexpr const char* kReleasing =
    "[time]\nend = 6e-5\n[time.stop]\nprobe = \"hit\"\nzero_for = 1e-5\n[output]\nseries_every = 1e-7\n"
    "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\n"
    "[[bodies]]\nname = \"left\"\nmaterial = \"glass\"\nmesh_size = 0.001\nvelocity = [5.0, 0.0]\n"
    "shape = { type = \"rectangle\", min = [-0.02005, -0.005], max = [-0.00005, 0.005] }\n"
    "[[bodies]]\nname = \"right\"\nmaterial = \"glass\"\nmesh_size = 0.001\nvelocity = [-3.0, 0.0]\n"
    "shape = { type = \"rectangle\", min = [0.00005, -0.005], max = [0.02005, 0.005] }\n"
    "[contact]\npairs = \"all\"\n[[probes]]\nname = \"hit\"\nkind = \"contact_force\"\nbetween = [\"left\", \"right\"]\n";

// Members that time.stop ended list where, in summary.csv's released_at: the member with
// zero_for 1e-5 s where the single run ends (its /meta released_at, to the 9 digits the summary
// writes), the one with 1.5e-5 s 5 us later to a sample interval (0.1 us).
TEST(Ensemble, MembersEndedByTimeStopListWhereTheyEnded) {
  const std::string scene = testing::temp_path("ens_release.toml"), dir = testing::temp_path("ens_release");
  std::ofstream(scene) << kReleasing;
  fs::remove_all(dir);
  ASSERT_EQ(run_cli("ensemble " + scene + " --members 1 --vary time.stop.zero_for=1e-5,1.5e-5 --jobs 2 --quiet "
                    "--out-dir " + dir), 0);
  const std::string single = testing::temp_path("ens_release_single.h5");
  ASSERT_EQ(run_cli("run " + scene + " --quiet -o " + single), 0);
  const double at = H5File::open_read(single).read_attr_double("/meta", "released_at");
  ASSERT_LT(at, 5.9e-5);
  const std::string csv = slurp(dir + "/summary.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "released_at") << header;
  std::istringstream rows(csv);
  std::string line;
  std::getline(rows, line);
  std::vector<double> ended;
  for (int k = 1; k <= 2; ++k) {
    ASSERT_TRUE(std::getline(rows, line));
    ended.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  }
  EXPECT_EQ(fmt::format("{:.9g}", ended[0]), fmt::format("{:.9g}", at));
  EXPECT_NEAR(ended[1] - ended[0], 5e-6, 1.01e-7) << ended[0] << " " << ended[1];
}

TEST(Ensemble, MembersEqualTheirSingleRunsAndTheSummaryListsThem) {
  const std::string dir = testing::temp_path("ens_a");
  fs::remove_all(dir);
  ASSERT_EQ(run_cli("ensemble " + kScene + " --members 3 --jobs 2 --quiet --out-dir " + dir), 0);
  const std::string single = testing::temp_path("ens_single.h5");
  const double children_before = children_cpu_seconds();
  ASSERT_EQ(run_cli("run " + kScene + " --quiet --set materials.glass.fracture.strength.seed=2 -o " + single), 0);
  const double single_cpu = children_cpu_seconds() - children_before;  // member 2's own run, CPU seconds
  expect_same_results(dir + "/member-0002.h5", single);
  const std::string csv = slurp(dir + "/summary.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "member,seed,status,wall_seconds,first_break_bar,broken_length,energy_error");
  std::istringstream rows(csv);
  std::string line;
  std::getline(rows, line);
  std::set<std::string> breaks;
  for (int k = 1; k <= 3; ++k) {
    ASSERT_TRUE(std::getline(rows, line));
    EXPECT_EQ(line.rfind(std::to_string(k) + "," + std::to_string(k) + ",done,", 0), 0u) << line;
    breaks.insert(line.substr(0, line.rfind(',', line.rfind(',') - 1)).substr(line.find(",done,") + 6));
  }
  EXPECT_EQ(breaks.size(), 3u) << "the three seeds should break the bar at three different times";
  const std::string js = slurp(dir + "/summary.json");
  EXPECT_NE(js.find("\"first_break_bar\": {\"n\": 3,"), std::string::npos) << js;
  EXPECT_NE(js.find("\"broke\": 3, \"fraction\": 1"), std::string::npos) << js;
  // The pool's use of the machine: its members' CPU seconds (from wait4) lie between 1.5 times
  // the single run's (three members of the same scene and end, each of about its work: CPU time,
  // so however busy the machine is; a pool that counted only some of a member's time would fall
  // below) and their processes' wall seconds plus 5 % (one thread each), and busy is them over
  // elapsed x cores.
  const std::string pool = slurp(dir + "/pool.json");
  auto number = [&](const std::string& key) {
    const std::size_t at = pool.find("\"" + key + "\": ");
    return at == std::string::npos ? -1.0 : std::stod(pool.substr(at + key.size() + 4));
  };
  const double cpu = number("member_cpu_seconds"), elapsed = number("elapsed_seconds"), cores = number("cores");
  const double wall_sum = number("member_wall_seconds");
  EXPECT_EQ(number("members_run"), 3) << pool;
  EXPECT_GT(cpu, 1.5 * single_cpu) << pool << " single run " << single_cpu << " s";
  EXPECT_LT(cpu, 1.05 * wall_sum) << pool;
  EXPECT_NEAR(number("busy"), cpu / (elapsed * cores), 1e-3) << pool;
  // A finished member's result moved away: the summary keeps its row, every digit as it was read
  // from the result (its kept values, member-0002.summary), and running again does not rerun it.
  ASSERT_TRUE(fs::exists(dir + "/member-0002.summary"));
  fs::rename(dir + "/member-0002.h5", dir + "/moved.h5");
  ASSERT_EQ(run_cli("ensemble " + kScene + " --members 3 --jobs 2 --quiet --out-dir " + dir), 0);
  EXPECT_FALSE(fs::exists(dir + "/member-0002.h5")) << "the finished member ran again";
  EXPECT_EQ(slurp(dir + "/summary.csv"), csv);
  EXPECT_EQ(slurp(dir + "/summary.json"), js);
}

TEST(Ensemble, AnInterruptedEnsembleContinuesWithoutRerunningFinishedMembers) {
  const std::string dir = testing::temp_path("ens_b");
  fs::remove_all(dir);
  // Members of about a second each (0.5 mm), one at a time, so the signal finds one running.
  const std::string args = kScene + " --members 3 --jobs 1 --quiet --set bodies.bar.mesh_size=0.0005 --out-dir " + dir;
  std::vector<std::string> argv_s = {SHATTER_BINARY, "ensemble"};
  std::istringstream words(args);
  for (std::string w; words >> w;) argv_s.push_back(w);
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, SHATTER_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(dir + "/member-0001.status") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // Member 2 is stepping once its result file exists: the member's clock starts before its run
  // opens the result, so from here its wall reaches the 100 ms waited below. (Its .out file is made
  // by the spawn, before the process has loaded, and on a busy machine that can be 50 ms earlier.)
  while (!fs::exists(dir + "/member-0002.h5") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGTERM);
  int ws = 0;
  waitpid(pid, &ws, 0);
  ASSERT_TRUE(WIFEXITED(ws));
  ASSERT_EQ(WEXITSTATUS(ws), 130) << "the ensemble should stop with 130 at a signal";
  ASSERT_FALSE(fs::exists(dir + "/member-0002.status")) << "member 2 finished before the signal; the test needs it running";
  EXPECT_TRUE(fs::exists(dir + "/member-0002.checkpoint.h5")) << "the stopped member should leave its checkpoint";
  // Its wall so far is kept (member-0002.segments: "-1 WALL"), and the finished member's wall
  // seconds add it to those of its continuation.
  double stopped_end = 0, stopped_wall = 0;
  std::istringstream(slurp(dir + "/member-0002.segments")) >> stopped_end >> stopped_wall;
  EXPECT_EQ(stopped_end, -1);
  EXPECT_GT(stopped_wall, 0.09) << "member 2 ran at least the 100 ms waited before the signal";
  const auto kept = fs::last_write_time(dir + "/member-0001.h5");
  ASSERT_EQ(run_cli("ensemble " + args), 0);
  std::string done_word;
  double member2_wall = 0;
  std::istringstream(slurp(dir + "/member-0002.status")) >> done_word >> member2_wall;
  EXPECT_GT(member2_wall, stopped_wall) << "the continued member's wall should add the stopped segment's";
  EXPECT_EQ(fs::last_write_time(dir + "/member-0001.h5"), kept) << "a finished member was run again";
  const std::string single = testing::temp_path("ens_single_b.h5");
  ASSERT_EQ(run_cli("run " + kScene + " --quiet --set bodies.bar.mesh_size=0.0005 "
                    "--set materials.glass.fracture.strength.seed=2 -o " + single), 0);
  expect_same_results(dir + "/member-0002.h5", single);  // stopped and continued = uninterrupted
  EXPECT_NE(slurp(dir + "/summary.csv").find("\n3,3,done,"), std::string::npos);
  // Run again with every member finished: nothing runs, and the pool's record of the two runs
  // that ran members (one line each) gains no line of an empty pool.
  const std::string pool = slurp(dir + "/pool.json");
  EXPECT_EQ(std::count(pool.begin(), pool.end(), '\n'), 2) << pool;
  ASSERT_EQ(run_cli("ensemble " + args), 0);
  EXPECT_EQ(slurp(dir + "/pool.json"), pool);
  // Other options for the same folder are refused, naming the first that differs.
  EXPECT_EQ(run_cli("ensemble " + args + " --set time.end=1e-5 > " + dir + "/refused.txt"), 2);
  EXPECT_NE(slurp(dir + "/refused.txt").find("set time.end=1e-5"), std::string::npos) << slurp(dir + "/refused.txt");
}

// Continued to a later end: a finished ensemble run with --checkpoint-every goes on from each
// member's end-of-run checkpoint when the same command asks for a later --end-time; every
// member then equals its single run to the later end bit for bit (the bar breaks between the
// two ends, so the continued part is not a quiet one), and its wall seconds add both segments.
// Without the checkpoints the later end is refused, naming --end-time.
TEST(Ensemble, AFinishedEnsembleContinuesToALaterEnd) {
  const std::string dir = testing::temp_path("ens_e"), bare = testing::temp_path("ens_e_bare");
  fs::remove_all(dir);
  fs::remove_all(bare);
  const std::string args = kScene + " --members 2 --jobs 2 --quiet --out-dir " + dir;
  ASSERT_EQ(run_cli("ensemble " + args + " --end-time 1e-5 --checkpoint-every 1e-5"), 0);
  const std::string first = slurp(dir + "/summary.csv");
  EXPECT_NE(first.find("\n2,2,done,"), std::string::npos) << first;
  ASSERT_EQ(run_cli("ensemble " + args + " --end-time 3e-5 --checkpoint-every 1e-5"), 0);
  const std::string single = testing::temp_path("ens_single_e.h5");
  ASSERT_EQ(run_cli("run " + kScene + " --quiet --end-time 3e-5 --set materials.glass.fracture.strength.seed=2 -o " + single), 0);
  expect_same_results(dir + "/member-0002.h5", single);
  const std::string segments = slurp(dir + "/member-0002.segments");
  ASSERT_EQ(segments.rfind("1.0000000000000001e-05 ", 0), 0u) << segments;
  std::istringstream st(slurp(dir + "/member-0002.status"));
  std::string word;
  double wall = 0;
  st >> word >> wall;
  EXPECT_EQ(word, "done");
  EXPECT_GT(wall, std::stod(segments.substr(segments.find(' ') + 1))) << "the wall seconds should add both segments";
  const std::string csv = slurp(dir + "/summary.csv");
  EXPECT_NE(csv.find("\n2,2,done,"), std::string::npos) << csv;
  EXPECT_NE(csv, first) << "the summary should be that of the later end (the bar breaks after 1e-5 s)";
  const std::string out = testing::temp_path("ens_e.txt");
  ASSERT_EQ(run_cli("ensemble " + kScene + " --members 2 --quiet --end-time 1e-5 --out-dir " + bare), 0);
  EXPECT_EQ(run_cli("ensemble " + kScene + " --members 2 --quiet --end-time 3e-5 --out-dir " + bare + " > " + out), 2);
  EXPECT_NE(slurp(out).find("--end-time: member-0001.h5 ended at 1e-05 s without a checkpoint"), std::string::npos)
      << slurp(out);
}

// An ensemble whose folder and scene moved (a checkout elsewhere) continues: the scene is
// known by its file name and its text's hash, so the same text under the same name elsewhere
// runs no finished member again, and other text under that name is refused, naming the hash.
TEST(Ensemble, AMovedEnsembleContinuesAndOtherSceneTextIsRefused) {
  const std::string a = testing::temp_path("ens_moved_a"), b = testing::temp_path("ens_moved_b");
  fs::remove_all(a), fs::remove_all(b);
  fs::create_directories(a + "/scenes");
  fs::copy_file(kScene, a + "/scenes/weibull-bar.toml");
  ASSERT_EQ(run_cli("ensemble " + a + "/scenes/weibull-bar.toml --members 2 --quiet --out-dir " + a + "/ens"), 0);
  fs::rename(a, b);
  const auto kept = fs::last_write_time(b + "/ens/member-0001.h5");
  ASSERT_EQ(run_cli("ensemble " + b + "/scenes/weibull-bar.toml --members 2 --quiet --out-dir " + b + "/ens"), 0);
  EXPECT_EQ(fs::last_write_time(b + "/ens/member-0001.h5"), kept) << "a finished member was run again";
  EXPECT_NE(slurp(b + "/ens/ensemble.txt").find("scene " + b + "/scenes/weibull-bar.toml\n"), std::string::npos)
      << "the definition should name the scene where it is now";
  std::ofstream(b + "/scenes/weibull-bar.toml", std::ios::app) << "\n# another text\n";
  const std::string out = testing::temp_path("ens_moved.txt");
  EXPECT_EQ(run_cli("ensemble " + b + "/scenes/weibull-bar.toml --members 2 --quiet --out-dir " + b + "/ens > " + out), 2);
  EXPECT_NE(slurp(out).find("it has \"scene_text_fnv1a "), std::string::npos) << slurp(out);
}

// The progress line's ETA takes every finished member at its status's wall (all its segments),
// also those finished before this invocation. Member 1 is made a 100 s member (its status
// rewritten) and members 2 and 3 are run again one at a time: the first line, before either
// finishes, gives 100 s x (1 waiting + half of 1 running) / 1 job = 150 s, "2.5 min". (Until
// 2026-12-25 it took only members finished in this invocation, so a continued ensemble's
// resumed members, finishing a last segment, made the rest look short.)
TEST(Ensemble, TheEtaCountsTheMembersFinishedBefore) {
  const std::string dir = testing::temp_path("ens_eta");
  fs::remove_all(dir);
  const std::string args = kScene + " --members 3 --jobs 1 --out-dir " + dir;
  ASSERT_EQ(run_cli("ensemble " + args + " --quiet"), 0);
  std::ofstream(dir + "/member-0001.status") << "done 100.000\n";
  for (const char* k : {"0002", "0003"})
    for (const char* ext : {".status", ".h5", ".summary"}) fs::remove(dir + "/member-" + k + ext);
  const std::string out = testing::temp_path("ens_eta.txt");
  ASSERT_EQ(run_cli("ensemble " + args + " > " + out), 0);
  const std::string text = slurp(out);
  const std::size_t at = text.find("ensemble: 1/3 done");
  ASSERT_NE(at, std::string::npos) << text;
  const std::string first = text.substr(at, text.find('\n', at) - at);
  EXPECT_EQ(first.rfind("ensemble: 1/3 done, 1 running, 0 failed, 1 waiting; ", 0), 0u) << text;
  ASSERT_NE(first.find(" elapsed, "), std::string::npos) << first;
  EXPECT_EQ(first.substr(first.find(" elapsed, ")), " elapsed, ETA 2.5 min") << text;
}

// --mesh-seeds: member k sets every `mesh_seed` key to its seed as well, so the members differ
// in their meshes too. Oracle: member 2 equals the single run with both seeds set to 2, bit for
// bit, and its nodes differ from member 1's (the bar's interior nodes moved by another seed);
// the option is part of the ensemble's definition (an ensemble without it is refused in that
// folder), and a scene without a mesh_seed key is refused, naming the option.
TEST(Ensemble, MeshSeedsGiveEachMemberItsOwnMesh) {
  const std::string dir = testing::temp_path("ens_mesh"), scene = testing::temp_path("ens_mesh.toml");
  fs::remove_all(dir);
  std::string text = slurp(kScene);
  const std::string body = "name = \"bar\"\n";
  ASSERT_NE(text.find(body), std::string::npos);
  text.insert(text.find(body) + body.size(), "mesh_seed = 7\n");
  std::ofstream(scene) << text;
  ASSERT_EQ(run_cli("ensemble " + scene + " --members 2 --jobs 2 --mesh-seeds --quiet --out-dir " + dir), 0);
  const std::string single = testing::temp_path("ens_mesh_single.h5");
  ASSERT_EQ(run_cli("run " + scene + " --quiet --set materials.glass.fracture.strength.seed=2 "
                    "--set bodies.0.mesh_seed=2 -o " + single), 0);
  expect_same_results(dir + "/member-0002.h5", single);
  H5File one = H5File::open_read(dir + "/member-0001.h5"), two = H5File::open_read(dir + "/member-0002.h5");
  EXPECT_FALSE(read_raw(one, "/mesh/nodes") == read_raw(two, "/mesh/nodes")) << "the members share one mesh";
  const std::string out = testing::temp_path("ens_mesh.txt");
  EXPECT_EQ(run_cli("ensemble " + scene + " --members 2 --quiet --out-dir " + dir + " > " + out), 2);
  EXPECT_NE(slurp(out).find("mesh_seeds"), std::string::npos) << slurp(out);
  EXPECT_EQ(run_cli("ensemble " + kScene + " --members 2 --mesh-seeds --quiet --out-dir " + dir + "_bare > " + out), 2);
  EXPECT_NE(slurp(out).find("--mesh-seeds: the scene has no `mesh_seed` key"), std::string::npos) << slurp(out);
}

TEST(Ensemble, AFailedMemberIsReportedAndTheOthersFinish) {
  const std::string dir = testing::temp_path("ens_c");
  fs::remove_all(dir);
  // A fixed step far past the stable one makes every member of that case fail (exit 1).
  const int rc = run_cli("ensemble " + kScene + " --members 2 --quiet --vary time.dt=1e-8,1e-6 --out-dir " + dir);
  EXPECT_EQ(rc, 1);
  const std::string csv = slurp(dir + "/summary.csv");
  EXPECT_NE(csv.find("member,seed,time.dt,status,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,1,1e-8,done,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n2,2,1e-8,done,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n3,1,1e-6,failed (exit "), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n4,2,1e-6,failed (exit "), std::string::npos) << csv;
}

TEST(Ensemble, BadInputNamesTheKey) {
  const std::string dir = testing::temp_path("ens_d"), out = testing::temp_path("ens_d.txt");
  fs::remove_all(dir);
  const std::string plain = std::string(SHATTER_SOURCE_DIR) + "/scenes/examples/default.toml";
  EXPECT_EQ(run_cli("ensemble " + plain + " --members 2 --out-dir " + dir + " > " + out), 2);
  EXPECT_NE(slurp(out).find("seed: the scene has no `seed` key"), std::string::npos) << slurp(out);
  EXPECT_EQ(run_cli("ensemble " + kScene + " --members 2 --vary materials.glass.densty=1,2 --out-dir " + dir + " > " + out), 2);
  EXPECT_NE(slurp(out).find("densty"), std::string::npos) << slurp(out);
  EXPECT_NE(slurp(out).find("did you mean density"), std::string::npos) << slurp(out);
}

}  // namespace
}  // namespace shatter
