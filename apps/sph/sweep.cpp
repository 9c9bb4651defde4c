#include "apps/sph/sweep.hpp"

#include <fcntl.h>
#include <omp.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "core/config/errors.hpp"
#include "core/io/run_summary.hpp"
#include "core/scene/scene.hpp"
#include "core/sweep/run_metrics.hpp"
#include "core/sweep/sweep_file.hpp"

namespace sph {

namespace fs = std::filesystem;
using sweep::Combination;

namespace {

// A line on stdout, which may be a pipe whose reader has gone (`sph sweep ... | head`):
// SIGPIPE is ignored (apps/sph/main.cpp) and the lost line does not stop the sweep.
template <class... Args>
void say(fmt::format_string<Args...> format, Args&&... args) {
  try {
    fmt::print(format, std::forward<Args>(args)...);
  } catch (const std::system_error&) {
  }
}

// SIGINT / SIGTERM: start no more runs, stop the running ones (each checkpoints), exit 5.
// Not `extern "C"`: that would be one global symbol with libsph's run handler.
volatile std::sig_atomic_t g_stop = 0;
void on_sweep_signal(int sig) {
  g_stop = sig;
}

// One line of the table.
struct Row {
  const Combination* c = nullptr;
  std::string outcome;  // completed, failed, invalid, interrupted, error
  std::string cause, message, check;
  double t = NAN, wall = NAN, pss = NAN;
  long long steps = 0, particles = 0, out = 0;
  sweep::RunMetrics m;
};

// What to do with a combination given its folder: it finished (done), it stopped part
// way with a checkpoint of this very scene (resume), or it was never run or ran another
// scene (fresh; `sph run` moves an earlier folder aside).
enum class Plan { done, resume, fresh, invalid };

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// summary.json is flat JSON, which is YAML.
std::optional<YAML::Node> read_summary(const fs::path& dir) {
  const fs::path p = dir / "summary.json";
  if (!fs::exists(p)) return std::nullopt;
  try {
    return YAML::LoadFile(p.string());
  } catch (const YAML::Exception&) {
    return std::nullopt;  // half written (killed while writing): not finished
  }
}

bool has_checkpoint(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir / "checkpoints", ec)) return false;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints", ec))
    if (e.path().extension() == ".ckpt") return true;
  return false;
}

Plan plan_for(const fs::path& dir, const std::string& hash) {
  if (!fs::exists(dir)) return Plan::fresh;
  if (const auto s = read_summary(dir)) {
    const std::string status = (*s)["status"] ? (*s)["status"].as<std::string>() : "";
    const std::string h = (*s)["scene_hash"] ? (*s)["scene_hash"].as<std::string>() : "";
    if (h == hash && (status == "completed" || status == "failed")) return Plan::done;
    if (h != hash) return Plan::fresh;
  }
  if (io::fnv1a_hex(read_text(dir / "scene.resolved.yaml")) == hash && has_checkpoint(dir)) return Plan::resume;
  return Plan::fresh;
}

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// The row of a run that ended (exit code `code`), from its folder.
void collect(Row& r, const fs::path& dir, const fs::path& log, int code, const sweep::Metrics& metrics) {
  const auto s = read_summary(dir);
  if (!s) {
    r.outcome = code == kExitInterrupted ? "interrupted" : "error";
    r.message = fmt::format("exit {}: {}", code, last_line(log));
    return;
  }
  const YAML::Node& y = *s;
  try {
    const std::string status = y["status"].as<std::string>();
    r.outcome = status == "completed" || status == "failed" || status == "interrupted" ? status : "error";
    r.cause = y["failure_cause"] ? y["failure_cause"].as<std::string>() : "";
    r.message = y["message"] ? y["message"].as<std::string>() : "";
    r.t = y["t"].as<double>();
    r.steps = y["steps"].as<long long>();
    r.particles = y["fluid_particles"].as<long long>() + y["wall_particles"].as<long long>();
    r.out = y["particles_out"].as<long long>();
    r.wall = y["wall_seconds"].as<double>();
    r.pss = y["particle_steps_per_second"].as<double>();
  } catch (const YAML::Exception& e) {  // a summary from another version of sph
    r.outcome = "error";
    r.message = fmt::format("exit {}: {} cannot be read: {}", code, (dir / "summary.json").string(), e.what());
    return;
  }
  if (!fs::exists(dir / "series.csv")) return;
  try {
    r.m = sweep::measure_run(metrics, dir / "series.csv");
  } catch (const std::exception& e) {
    r.message += (r.message.empty() ? "" : "; ") + std::string("metrics: ") + e.what();
  }
  if (r.outcome != "completed") {  // errors over part of the record would flatter a failed run
    r.m.front_error = r.m.pressure_error = NAN;
    r.m.front_points = r.m.pressure_points = 0;
  }
}

std::string csv_cell(const std::string& s) {
  std::string clean;
  for (char ch : s) clean += (ch == '\n' || ch == '\r') ? ' ' : ch;
  if (clean.find_first_of(",\"") == std::string::npos) return clean;
  std::string q = "\"";
  for (char ch : clean) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string num(double v, const char* f = "{:.6g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : "";
}

// The choice keys of every run, in order of first appearance: the table's columns.
std::vector<std::string> choice_keys(const sweep::SweepFile& sw) {
  std::vector<std::string> keys;
  for (const auto& c : sw.runs)
    for (const auto& [k, v] : c.choices)
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  return keys;
}

void write_table(const fs::path& file, const sweep::SweepFile& sw, const std::vector<Row>& rows) {
  const auto keys = choice_keys(sw);
  std::string out = "name,group";
  for (const auto& k : keys) out += fmt::format(",{}", csv_cell(k));
  out +=
      ",outcome,cause,t_end_s,steps,particles,wall_s,particle_steps_per_s,front_error_pct,front_points,"
      "pressure_error_pct,pressure_points,pressure_noise_Pa,max_density_deviation,particles_out,expect,check,message\n";
  for (const auto& r : rows) {
    if (r.outcome.empty()) continue;  // not run yet
    out += fmt::format("{},{}", csv_cell(r.c->name), csv_cell(r.c->group));
    for (const auto& k : keys) {
      std::string v;
      for (const auto& [ck, cv] : r.c->choices)
        if (ck == k) v = cv;
      out += fmt::format(",{}", csv_cell(v));  // (not "," + cell: a false -Wrestrict in GCC 12)
    }
    out += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.outcome, r.cause, num(r.t), r.steps,
                       r.particles, num(r.wall, "{:.4g}"), num(r.pss, "{:.4g}"), num(r.m.front_error, "{:.4g}"),
                       r.m.front_points, num(r.m.pressure_error, "{:.4g}"), r.m.pressure_points,
                       num(r.m.pressure_noise, "{:.4g}"), num(r.m.max_density_deviation, "{:.4g}"), r.out,
                       r.c->expect ? r.c->expect->text() : "", r.check, csv_cell(r.message));
  }
  const fs::path tmp = file.string() + ".tmp";
  std::ofstream(tmp) << out;
  fs::rename(tmp, file);
}

void write_meta(const fs::path& file, const sweep::SweepFile& sw) {
  auto quote = [](const std::string& s) { return "\"" + s + "\""; };
  std::vector<std::string> keys, maps;
  for (const auto& k : choice_keys(sw)) keys.push_back(quote(k));
  for (const auto& m : sw.charts.maps)
    maps.push_back(fmt::format("{{\"x\": {}, \"y\": {}, \"panels\": {}, \"group\": {}}}", quote(m.x), quote(m.y),
                               quote(m.panels), quote(m.group)));
  std::ofstream(file) << fmt::format(
      "{{\n  \"name\": {},\n  \"sweep_file\": {},\n  \"table\": \"sweep.csv\",\n  \"choice_keys\": [{}],\n"
      "  \"charts\": {{\"error\": {}, \"maps\": [{}]}}\n}}\n",
      quote(sw.name), quote(fs::absolute(sw.file).string()), fmt::join(keys, ", "), quote(sw.charts.error),
      fmt::join(maps, ", "));
}

// Committed errors: name -> (front %, pressure %).
std::map<std::string, std::pair<double, double>> read_expected(const fs::path& file) {
  std::map<std::string, std::pair<double, double>> out;
  std::ifstream in(file);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::stringstream ss(line);
    std::string name, f, p;
    std::getline(ss, name, ',');
    std::getline(ss, f, ',');
    std::getline(ss, p, ',');
    out[name] = {f.empty() ? NAN : std::stod(f), p.empty() ? NAN : std::stod(p)};
  }
  return out;
}

void write_expected(const fs::path& file, const std::vector<Row>& rows) {
  std::string out =
      "# Committed errors of the sweep's runs (sph sweep --write-expected): --check fails a run whose error\n"
      "# exceeds its value here by more than the sweep file's tolerance.\nname,front_error_pct,pressure_error_pct\n";
  for (const auto& r : rows)
    if (r.outcome == "completed")
      out += fmt::format("{},{},{}\n", r.c->name, num(r.m.front_error, "{:.4g}"), num(r.m.pressure_error, "{:.4g}"));
  std::ofstream(file) << out;
}

// The run's verdict against its expectation and the committed errors; "" if none apply.
std::string judge(const Row& r, const sweep::SweepFile& sw,
                  const std::map<std::string, std::pair<double, double>>& expected) {
  std::vector<std::string> fails;
  if (r.c->expect) {
    const auto& e = *r.c->expect;
    if (!e.accepts(r.outcome, r.cause))
      fails.push_back(
          fmt::format("expected {}, got {}", e.text(), r.cause.empty() ? r.outcome : r.outcome + ":" + r.cause));
    if (e.max_particles_out >= 0 && r.out > e.max_particles_out)
      fails.push_back(fmt::format("{} particles out, at most {} expected", r.out, e.max_particles_out));
  }
  if (const auto it = expected.find(r.c->name); it != expected.end() && r.outcome == "completed") {
    auto over = [&](const char* what, double got, double want) {
      if (!std::isfinite(want)) return;
      const double bound = want * (1 + sw.tolerance.relative) + sw.tolerance.absolute;
      if (!std::isfinite(got) || got > bound)
        fails.push_back(fmt::format("{} error {}% above the committed {:.4g}% (bound {:.4g}%)", what,
                                    num(got, "{:.4g}"), want, bound));
    };
    over("front", r.m.front_error, it->second.first);
    over("pressure", r.m.pressure_error, it->second.second);
  }
  if (fails.empty()) return (r.c->expect || expected.count(r.c->name)) ? "ok" : "";
  return "FAIL: " + fmt::format("{}", fmt::join(fails, "; "));
}

fs::path self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("sph") : p;
}

// The chart script: beside the sources (build tree) or installed (share/sph).
fs::path chart_script() {
#ifdef SPH_SWEEP_CHARTS
  if (fs::exists(SPH_SWEEP_CHARTS)) return SPH_SWEEP_CHARTS;
#endif
  const fs::path installed = self_exe().parent_path().parent_path() / "share" / "sph" / "sweep_charts.py";
  return fs::exists(installed) ? installed : fs::path{};
}

pid_t launch(const std::vector<std::string>& args, const fs::path& log, int threads) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // The child: stopped (SIGTERM: a checkpoint, exit 5) if the sweep dies, so that no
  // orphan goes on writing into a folder the restarted sweep reruns.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
  }
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  _exit(127);
}

}  // namespace

int run_sweep(const SweepOptions& opt) {
  sweep::SweepFile sw;
  try {
    sw = sweep::load_sweep(opt.file);
  } catch (const SceneError& e) {
    fmt::print(stderr, "error: the sweep cannot be run:\n{}\n", e.what());
    return kExitSceneError;
  }
  const fs::path dir = opt.output_dir.empty() ? fs::path("results") / "sweeps" / sw.name : fs::path(opt.output_dir);
  const int threads = opt.threads > 0 ? opt.threads : std::max(1, omp_get_num_procs() / std::max(1, opt.jobs));

  // Every combination checked as a scene first: a refused one is a row (invalid), not a run.
  std::vector<Row> rows(sw.runs.size());
  std::vector<std::string> hashes(sw.runs.size());
  std::vector<Plan> plans(sw.runs.size());
  const auto level = spdlog::get_level();
  spdlog::set_level(spdlog::level::warn);  // each run logs its own scene's notes
  for (std::size_t i = 0; i < sw.runs.size(); ++i) {
    rows[i].c = &sw.runs[i];
    try {
      const Scene scene = load_scene(sw.runs[i].base, sw.runs[i].sets);
      hashes[i] = io::fnv1a_hex(scene.resolved_text());
      plans[i] = plan_for(dir / "runs" / sw.runs[i].name, hashes[i]);
    } catch (const SceneError& e) {
      plans[i] = Plan::invalid;
      rows[i].outcome = "invalid";
      const auto& is = e.issues();
      rows[i].message = is.empty() ? e.what() : is.front().format();
      if (is.size() > 1) rows[i].message += fmt::format(" (and {} more)", is.size() - 1);
    }
  }
  spdlog::set_level(level);
  if (opt.list) {
    const char* names[] = {"finished", "resume", "run", "invalid"};
    for (std::size_t i = 0; i < sw.runs.size(); ++i) {
      say("{:<9} {}  --set {}\n", names[static_cast<int>(plans[i])], sw.runs[i].name, fmt::join(sw.runs[i].sets, " "));
      if (plans[i] == Plan::invalid) say("          {}\n", rows[i].message);
    }
    return kExitOk;
  }
  // Refused combinations are rows of the table, but a sweep none of whose runs can start
  // is a mistake in the sweep file (a misspelt value), not a result.
  const auto invalid = static_cast<std::size_t>(std::count(plans.begin(), plans.end(), Plan::invalid));
  if (invalid > 0) {
    std::size_t shown = 0;
    for (std::size_t i = 0; i < sw.runs.size() && shown < 3; ++i)
      if (plans[i] == Plan::invalid && !(sw.runs[i].expect && sw.runs[i].expect->accepts("invalid", ""))) {
        fmt::print(stderr, "{} is invalid: {}\n", sw.runs[i].name, rows[i].message);
        ++shown;
      }
    if (invalid == sw.runs.size()) {
      fmt::print(stderr, "error: every run of {} is refused by the scene checks: nothing to run\n", opt.file);
      return kExitSceneError;
    }
  }

  std::error_code ec;
  fs::create_directories(dir / "runs", ec);
  fs::create_directories(dir / "logs", ec);
  if (ec) {
    fmt::print(stderr, "error: cannot create {}: {}\n", dir.string(), ec.message());
    return kExitIoError;
  }
  // One sweep per folder at a time.
  const int lock = open((dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  if (lock < 0 || flock(lock, LOCK_EX | LOCK_NB) != 0) {
    fmt::print(stderr, "error: another sweep is running in {} (or its lock file cannot be opened)\n", dir.string());
    return kExitIoError;
  }
  fs::copy_file(sw.file, dir / "sweep.yaml", fs::copy_options::overwrite_existing, ec);
  write_meta(dir / "sweep.json", sw);

  std::vector<std::size_t> queue;
  std::size_t reused = 0;
  for (std::size_t i = 0; i < sw.runs.size(); ++i) {
    const fs::path rd = dir / "runs" / sw.runs[i].name;
    if (plans[i] == Plan::done) {
      collect(rows[i], rd, dir / "logs" / (sw.runs[i].name + ".log"), 0, sw.metrics);
      ++reused;
    } else if (plans[i] != Plan::invalid) {
      queue.push_back(i);
    }
  }
  if (!opt.quiet)
    fmt::print(
        "sweep {}: {} runs ({} finished before, {} invalid, {} to run), {} at a time, {} threads each\n  in {}\n",
        sw.name, sw.runs.size(), reused, invalid, queue.size(), opt.jobs, threads, dir.string());

  struct sigaction sa {};
  sa.sa_handler = on_sweep_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const fs::path exe = self_exe();
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = sw.runs.size() - queue.size();  // finished before, or invalid
  const std::size_t total = sw.runs.size();
  bool forwarded = false;
  while (next < queue.size() || !running.empty()) {
    while (!g_stop && next < queue.size() && static_cast<int>(running.size()) < std::max(1, opt.jobs)) {
      const std::size_t i = queue[next++];
      const Combination& c = sw.runs[i];
      const fs::path rd = dir / "runs" / c.name;
      std::vector<std::string> args = {exe.string(), "run"};
      if (plans[i] == Plan::resume) {
        args.insert(args.end(), {"--resume", rd.string(), "-q"});
      } else {
        args.insert(args.end(), {c.base.string(), "-o", rd.string(), "-q"});
        if (!c.sets.empty()) {
          args.push_back("--set");
          args.insert(args.end(), c.sets.begin(), c.sets.end());
        }
      }
      const pid_t pid = launch(args, dir / "logs" / (c.name + ".log"), threads);
      if (pid < 0) {
        fmt::print(stderr, "error: cannot start a run: {}\n", std::strerror(errno));
        g_stop = SIGTERM;
        break;
      }
      running[pid] = i;
    }
    if (g_stop && !forwarded) {  // stop the runs: each writes a checkpoint and exits 5
      for (const auto& [pid, i] : running) kill(pid, SIGTERM);
      forwarded = true;
    }
    if (running.empty()) break;
    int status = 0;
    // Polled, not blocking: a signal that lands between the loop's check of g_stop and a
    // blocking wait would go unseen until a run ended.
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      usleep(20000);
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const Combination& c = sw.runs[i];
    collect(rows[i], dir / "runs" / c.name, dir / "logs" / (c.name + ".log"), code, sw.metrics);
    ++done;
    write_table(dir / "sweep.csv", sw, rows);
    if (!opt.quiet) {
      std::string what = rows[i].outcome;
      if (!rows[i].cause.empty()) what += fmt::format(" ({} at t = {:.4g} s)", rows[i].cause, rows[i].t);
      if (std::isfinite(rows[i].m.front_error)) what += fmt::format(", front error {:.2f}%", rows[i].m.front_error);
      if (std::isfinite(rows[i].m.pressure_error))
        what += fmt::format(", pressure error {:.2f}%", rows[i].m.pressure_error);
      say("[{}/{}] {}: {} in {:.1f} s\n", done, total, c.name, what, rows[i].wall);
      std::fflush(stdout);
    }
  }

  // The verdicts, the table, the committed errors, the charts.
  const auto expected = sw.expected_errors.empty() || !fs::exists(sw.expected_errors)
                            ? std::map<std::string, std::pair<double, double>>{}
                            : read_expected(sw.expected_errors);
  int failed_checks = 0, unfinished = 0;
  for (auto& r : rows) {
    if (r.outcome.empty() || r.outcome == "interrupted") {
      ++unfinished;
      continue;
    }
    r.check = judge(r, sw, expected);
    if (r.check.rfind("FAIL", 0) == 0) ++failed_checks;
  }
  write_table(dir / "sweep.csv", sw, rows);
  if (opt.write_expected && !sw.expected_errors.empty() && unfinished == 0) {
    write_expected(sw.expected_errors, rows);
    say("wrote the committed errors: {}\n", sw.expected_errors.string());
  }
  if (g_stop || unfinished > 0) {
    fmt::print(stderr,
               "sweep interrupted: {} of {} runs unfinished (checkpointed); the same command goes on with them\n",
               unfinished, total);
    return kExitInterrupted;
  }
  if (!opt.quiet) say("table: {}\n", (dir / "sweep.csv").string());
  if (opt.charts) {
    const fs::path script = chart_script();
    if (script.empty() || !fs::exists("/usr/bin/python3")) {
      say("charts: skipped (needs /usr/bin/python3 with numpy and matplotlib and apps/sweep/sweep_charts.py)\n");
    } else {
      std::fflush(stdout);
      const std::string cmd = fmt::format("/usr/bin/python3 '{}' '{}'", script.string(), dir.string());
      if (std::system(cmd.c_str()) != 0) fmt::print(stderr, "charts: failed ({})\n", cmd);
    }
  }
  for (const auto& r : rows)
    if (r.check.rfind("FAIL", 0) == 0) fmt::print(stderr, "check: {}: {}\n", r.c->name, r.check);
  if (opt.check && failed_checks > 0) {
    fmt::print(stderr, "sweep check failed: {} of {} runs missed their expectation\n", failed_checks, total);
    return kExitCheckFailed;
  }
  if (opt.check) say("sweep check passed: every run met its expectation\n");
  return kExitOk;
}

}  // namespace sph
