// The lock-step coordinator: waits for every node of the case, checks that they fit
// together, publishes the run plan, then drives every step (and coupling iteration)
// by one StepCommand and waits for every node's StepReport before the next one.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "partita/coordinator/restart_case.hpp"
#include "partita/coordinator/run_config.hpp"
#include "partita/coupling/safe_name_option.hpp"
#include "partita/coupling/state_io.hpp"

namespace partita {
namespace {

using Clock = std::chrono::steady_clock;
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted.store(true); }

struct RunFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct NodeState {
  contract::Participant announcement;
  std::string prefix;  // DDS GUID prefix of its participant
};

class Coordinator {
 public:
  Coordinator(RunConfig config, std::string run_id, std::string output_dir, const DdsOptions& dds)
      : config_(std::move(config)), run_id_(std::move(run_id)), output_dir_(std::move(output_dir)),
        session_(dds, "coordinator") {
    announce_reader_ = session_.reader<contract::Participant>(topics::kParticipant, TopicKind::Static);
    report_reader_ = session_.reader<contract::StepReport>(topics::kStepReport, TopicKind::Stream);
    command_writer_ = session_.writer<contract::StepCommand>(topics::kStepCommand, TopicKind::Stream);
    plan_writer_ = session_.writer<contract::RunPlan>(topics::kRunPlan, TopicKind::Static);
    monitor_writer_ = session_.writer<contract::Monitor>(topics::kMonitor, TopicKind::Stream);
    for (const auto& n : config_.nodes) expected_.insert(n.instance);
  }

  int run() {
    std::filesystem::create_directories(output_dir_);
    spdlog::info("coordinator: run '{}' on DDS domain {} partition {}, waiting for {} node(s): {}", run_id_,
                 session_.domain(), session_.partition(), expected_.size(), fmt::join(expected_, ", "));
    try {
      discover();
      contract::RunPlan plan = build_plan(config_, run_id_, announcements());
      // Each input's producer by its DDS identity too: a consumer drops samples from any
      // other writer, so a foreign participant cannot feed the run.
      for (auto& b : plan.bindings()) b.producer_participant(nodes_.at(b.producer()).prefix);
      plan_writer_.write(plan);
      for (const auto& b : plan.bindings())
        spdlog::info("coordinator: {} reads {} mesh '{}' from {}{}", b.consumer(), b.topic(), b.mesh_id(),
                     b.producer(), b.lagged() ? " (feedback: previous iteration)" : "");
      wait_for_matching();
      drive();
      stop_all();
      spdlog::info("coordinator: run '{}' finished: {} steps, {} coupling iterations in {:.2f} s", run_id_,
                   config_.steps, total_iterations_, seconds_since(start_));
      return 0;
    } catch (const PlanError& e) {
      spdlog::error("coordinator: the nodes do not fit together: {}", e.what());
      stop_all();
      return 2;
    } catch (const RunFailure& e) {
      spdlog::error("coordinator: run failed: {}", e.what());
      stop_all();
      return 1;
    } catch (const std::exception& e) {  // DDS, file system: still stop every node
      spdlog::error("coordinator: run failed at step {} iteration {}: {}", step_, iteration_, e.what());
      stop_all();
      return 1;
    }
  }

 private:
  static double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

  std::vector<contract::Participant> announcements() const {
    std::vector<contract::Participant> out;
    for (const auto& [name, n] : nodes_) out.push_back(n.announcement);
    return out;
  }

  std::string describe(const std::string& instance) const {
    auto it = nodes_.find(instance);
    if (it == nodes_.end()) return fmt::format("node '{}'", instance);
    const auto& a = it->second.announcement;
    return fmt::format("node '{}' (role {}, pid {} on {})", instance, a.role(), a.pid(), a.host());
  }

  void poll_common() {
    if (g_interrupted.load()) throw RunFailure("interrupted by signal");
    for (auto& r : announce_reader_.take_all()) {
      const auto& a = r.data;
      if (a.run_id() != run_id_) continue;
      if (!expected_.count(a.instance())) {
        spdlog::warn("coordinator: ignoring node '{}' (role {}), which the case does not list", a.instance(), a.role());
        continue;
      }
      if (a.contract() != kContractVersion)
        throw RunFailure(fmt::format("node '{}' speaks contract version {}, this coordinator speaks {}", a.instance(),
                                     a.contract(), kContractVersion));
      for (const auto& n : config_.nodes)
        if (n.instance == a.instance() && !n.role.empty() && n.role != a.role())
          throw RunFailure(fmt::format("{}: node '{}' announces role '{}', the case expects '{}'", config_.case_file,
                                       a.instance(), a.role(), n.role));
      if (nodes_.count(a.instance()) && nodes_[a.instance()].prefix != r.writer_prefix)
        throw RunFailure(fmt::format("two processes announce themselves as node '{}' (pids {} and {})", a.instance(),
                                     nodes_[a.instance()].announcement.pid(), a.pid()));
      nodes_[a.instance()] = NodeState{a, r.writer_prefix};
      spdlog::info("coordinator: {} joined (version {}, {} stage(s))", describe(a.instance()), a.version(),
                   a.stages().size());
    }
    std::vector<std::string> left;
    for (const auto& gone : session_.take_departed())
      for (const auto& [name, n] : nodes_)
        if (n.prefix == gone && departed_.insert(name).second) left.push_back(describe(name));
    if (!left.empty())
      throw RunFailure(fmt::format("{} left the run at step {} iteration {} (process ended or lease expired)",
                                   fmt::join(left, ", "), step_, iteration_));
  }

  void discover() {
    const auto deadline = Clock::now() + std::chrono::duration<double>(config_.discovery_timeout);
    while (nodes_.size() < expected_.size()) {
      poll_common();
      if (nodes_.size() == expected_.size()) break;
      if (Clock::now() > deadline) {
        std::vector<std::string> missing;
        for (const auto& e : expected_)
          if (!nodes_.count(e)) missing.push_back(e);
        throw RunFailure(fmt::format("no announcement within {} s from node(s): {}", config_.discovery_timeout,
                                     fmt::join(missing, ", ")));
      }
      session_.wait(std::chrono::milliseconds(100));
    }
  }

  void wait_for_matching() {
    const auto n = static_cast<int>(expected_.size());
    const auto deadline = Clock::now() + std::chrono::duration<double>(config_.discovery_timeout);
    while (command_writer_.matched() < n || report_reader_.matched() < n) {
      poll_common();
      if (Clock::now() > deadline)
        throw RunFailure(fmt::format("only {} of {} nodes subscribed to commands within {} s",
                                     command_writer_.matched(), n, config_.discovery_timeout));
      session_.wait(std::chrono::milliseconds(20));
    }
  }

  // A fresh run starts its histories; a run restarted from step n into an output that
  // already holds them keeps their header and rows of steps 0..n and appends after them
  // (the rows of a continuation that crashed after n go: they are computed again). The
  // headers of monitors.csv and timings.csv follow from the first reports.
  void open_histories(long keep_through) {
    const std::string iterations_header = "step,iteration,field,absolute,relative";
    auto open = [&](std::ofstream& out, const std::string& name) {
      const std::string file = output_dir_ + "/" + name;
      auto kept = keep_through >= 0 ? rows_through(file, keep_through) : std::pair<std::string, std::string>{};
      out.open(file, std::ios::trunc);
      if (!out) throw RunFailure(fmt::format("cannot write the histories in {}", output_dir_));
      out << kept.second;
      return kept.first;
    };
    existing_headers_["iterations.csv"] = open(iterations_csv_, "iterations.csv");
    existing_headers_["timings.csv"] = open(timings_csv_, "timings.csv");
    existing_headers_["monitors.csv"] = open(monitors_csv_, "monitors.csv");
    write_header(iterations_csv_, "iterations.csv", iterations_header);
  }

  // The header of an existing history, and it with the rows of steps <= last ({"", ""} if none).
  std::pair<std::string, std::string> rows_through(const std::string& file, long last) {
    std::ifstream in(file);
    std::string header, line, out;
    if (!in || !std::getline(in, header) || header.empty()) return {};
    out = header + "\n";
    long rows = 0;
    while (std::getline(in, line)) {
      char* end = nullptr;
      const long step = std::strtol(line.c_str(), &end, 10);
      if (end == line.c_str() || step > last) continue;
      out += line + "\n";
      ++rows;
    }
    spdlog::info("coordinator: {}: kept the {} row(s) of steps up to {}, appending after them", file, rows, last);
    return {header, out};
  }

  // A new history gets its header; one continued must have had the same columns.
  void write_header(std::ofstream& out, const std::string& name, const std::string& header) {
    const std::string& existing = existing_headers_[name];
    if (existing.empty())
      out << header << "\n";
    else if (existing != header)
      throw RunFailure(fmt::format("{}/{} has other columns than this run writes ({} against {}): restart into another --output",
                                   output_dir_, name, existing, header));
  }

  // Sends one command and collects the report of every node for it.
  std::map<std::string, contract::StepReport> round(contract::Action action, std::uint32_t step, std::uint32_t it,
                                                    double time, const std::string& argument = "") {
    contract::StepCommand cmd;
    cmd.run_id(run_id_);
    cmd.sequence_number(++sequence_);
    cmd.action(action);
    cmd.step(step);
    cmd.iteration(it);
    cmd.time(time);
    cmd.dt(config_.dt);
    cmd.argument(argument);
    command_writer_.write(cmd);
    std::map<std::string, contract::StepReport> reports;
    // Step 0 holds the starting solutions (a fluid node's steady start can take minutes).
    const bool start = action == contract::ADVANCE && step == 0;
    const double limit = start ? config_.start_timeout : config_.step_timeout;
    const auto sent = Clock::now();
    const auto deadline = sent + std::chrono::duration<double>(limit);
    auto note = sent + std::chrono::seconds(30);
    auto late = [&] {
      std::vector<std::string> out;
      for (const auto& e : expected_)
        if (!reports.count(e)) out.push_back(describe(e));
      return out;
    };
    while (reports.size() < expected_.size()) {
      poll_common();
      for (auto& r : report_reader_.take_all()) {
        const auto& rep = r.data;
        if (rep.run_id() != run_id_ || !expected_.count(rep.instance())) continue;
        if (r.writer_prefix != nodes_[rep.instance()].prefix) {  // not the participant that announced the instance
          if (dropped_reports_++ == 0 || dropped_reports_ % 100 == 0)
            spdlog::warn("coordinator: dropped a report as '{}' from participant {}, which did not announce '{}' ({} dropped so far)",
                         rep.instance(), r.writer_prefix, rep.instance(), dropped_reports_);
          continue;
        }
        if (rep.status() == contract::FAILED)
          throw RunFailure(fmt::format("{} failed at step {} iteration {}: {}", describe(rep.instance()), rep.step(),
                                       rep.iteration(), rep.message()));
        if (rep.sequence_number() == sequence_ && !reports.count(rep.instance())) {
          reports[rep.instance()] = rep;
          last_reporter_ = rep.instance();
        }
      }
      if (reports.size() == expected_.size()) break;
      const auto now = Clock::now();
      if (now > deadline)
        throw RunFailure(fmt::format("{} did not report step {} iteration {} within the {} s deadline ({}){}", fmt::join(late(), ", "),
                                     step, it, limit, start ? "run.start_timeout" : "run.step_timeout",
                                     start ? "; step 0 holds each node's starting solution (a fluid node's initial.steady_iterations "
                                             "or pseudo_steps): raise run.start_timeout if it needs longer"
                                           : ""));
      if (now > note) {  // a long wait is shown, not silent: the nodes' logs show their progress
        note += std::chrono::seconds(30);
        spdlog::info("coordinator: waiting {:.0f} s for {} at step {} iteration {} (deadline in {:.0f} s{})",
                     std::chrono::duration<double>(now - sent).count(), fmt::join(late(), ", "), step, it,
                     std::chrono::duration<double>(deadline - now).count(),
                     start ? "; step 0 holds the starting solutions, whose progress the nodes' logs show" : "");
      }
      session_.wait(std::chrono::milliseconds(200));
    }
    return reports;
  }

  // A step far slower than the ones before (a network outage ridden out, a node stalled
  // for a while) is reported, naming the node whose report came last.
  void note_slow_step(long n, double wall) {
    if (n > first_step_ + 5 && wall > std::max(5.0, 20.0 * typical_step_))
      spdlog::warn("coordinator: step {} took {:.1f} s, {:.0f} times the usual {:.3f} s (a network outage or a stalled node?); "
                   "the last report came from {}",
                   n, wall, wall / typical_step_, typical_step_, describe(last_reporter_));
    if (n > first_step_)  // step 0 holds the starting solutions
      typical_step_ = typical_step_ > 0.0 ? std::min(0.9 * typical_step_ + 0.1 * wall, 2.0 * typical_step_) : wall;
  }

  bool converged(const std::map<std::string, contract::StepReport>& reports, int iteration_count) {
    if (iteration_count < config_.convergence.min_iterations) return false;
    for (const auto& field : config_.convergence.fields) {
      double abs = -1.0, rel = -1.0;
      for (const auto& [name, rep] : reports)
        for (const auto& r : rep.residuals())
          if (r.field() == field) {
            abs = std::max(abs, r.absolute());
            rel = std::max(rel, r.relative());
          }
      if (abs < 0.0) return false;  // not measured in this iteration
      if (config_.convergence.absolute >= 0.0 && !(abs <= config_.convergence.absolute)) return false;
      if (config_.convergence.relative >= 0.0 && !(rel <= config_.convergence.relative)) return false;
    }
    return true;
  }

  void record_iteration(std::uint32_t step, std::uint32_t k, const std::map<std::string, contract::StepReport>& reps) {
    for (const auto& [name, rep] : reps) compute_in_step_[name] += rep.compute_time();
    for (const auto& [name, rep] : reps)
      for (const auto& r : rep.residuals())
        iterations_csv_ << fmt::format("{},{},{},{:.17g},{:.17g}\n", step, k, r.field(), r.absolute(), r.relative());
  }

  void record_step(std::uint32_t step, double time, int iterations,
                   const std::map<std::string, contract::StepReport>& reps, double wall) {
    // Wall-clock figures (monitors named *_seconds) go to timings.csv, so that
    // monitors.csv holds only what the equations determine and is bitwise reproducible.
    std::vector<std::pair<std::string, double>> values, clock_values;
    values.emplace_back("coordinator.foreign_dropped", static_cast<double>(dropped_reports_));  // forged reports so far
    for (const auto& [name, rep] : reps)
      for (const auto& m : rep.monitors()) {
        const bool clock = m.name().size() > 8 && m.name().compare(m.name().size() - 8, 8, "_seconds") == 0;
        (clock ? clock_values : values).emplace_back(name + "." + m.name(), m.value());
      }
    if (!histories_started_) {
      histories_started_ = true;
      for (const auto& [n, v] : values) monitor_columns_.push_back(n);
      for (const auto& [n, v] : clock_values) clock_columns_.push_back(n);
      std::string timings = "step,iterations,wall_time";
      for (const auto& e : expected_) timings += "," + e;
      for (const auto& e : expected_) timings += "," + e + ".compute";
      for (const auto& c : clock_columns_) timings += "," + c;
      write_header(timings_csv_, "timings.csv", timings);
      write_header(monitors_csv_, "monitors.csv",
                   fmt::format("step,time,iterations{}{}", monitor_columns_.empty() ? "" : ",", fmt::join(monitor_columns_, ",")));
      // A progress entry that names no monitor would show nothing, silently: say so once.
      for (const auto& name : config_.progress_monitors)
        if (std::find(monitor_columns_.begin(), monitor_columns_.end(), name) == monitor_columns_.end() &&
            std::find(clock_columns_.begin(), clock_columns_.end(), name) == clock_columns_.end())
          spdlog::warn("coordinator: {}: run.progress names '{}', which no node reports; the monitors are: {}", config_.case_file,
                       name, fmt::join(monitor_columns_, ", "));
    }
    monitors_csv_ << fmt::format("{},{:.17g},{}", step, time, iterations);
    for (const auto& c : monitor_columns_) {
      auto it = std::find_if(values.begin(), values.end(), [&](const auto& p) { return p.first == c; });
      monitors_csv_ << (it == values.end() ? std::string(",") : fmt::format(",{:.17g}", it->second));
    }
    monitors_csv_ << "\n";
    monitors_csv_.flush();
    iterations_csv_.flush();
    timings_csv_ << fmt::format("{},{},{:.6f}", step, iterations, wall);
    for (const auto& e : expected_) timings_csv_ << fmt::format(",{:.6f}", reps.at(e).wall_time());
    for (const auto& e : expected_) timings_csv_ << fmt::format(",{:.6f}", compute_in_step_[e]);
    for (const auto& c : clock_columns_) {
      auto it = std::find_if(clock_values.begin(), clock_values.end(), [&](const auto& p) { return p.first == c; });
      timings_csv_ << (it == clock_values.end() ? std::string(",") : fmt::format(",{:.6f}", it->second));
    }
    compute_in_step_.clear();
    timings_csv_ << "\n";
    timings_csv_.flush();

    contract::Monitor m;
    m.tag().run_id(run_id_);
    m.tag().step(step);
    m.tag().iteration(static_cast<uint32_t>(iterations - 1));
    m.tag().time(time);
    m.source("coordinator");
    values.insert(values.end(), clock_values.begin(), clock_values.end());  // the topic carries both
    for (const auto& [n, v] : values) {
      contract::MonitorValue mv;
      mv.name(n);
      mv.value(v);
      m.values().push_back(mv);
    }
    contract::MonitorValue it;
    it.name("coupling_iterations");
    it.value(iterations);
    m.values().push_back(it);
    monitor_writer_.write(m);
    last_values_ = std::move(values);
  }

  void progress(std::uint32_t step, double time, int iterations, double wall) {
    const double elapsed = seconds_since(start_);
    const bool last = static_cast<long>(step) == config_.steps;
    if (!last && static_cast<long>(step) != first_step_ && seconds_since(last_progress_) < 2.0) return;
    last_progress_ = Clock::now();
    const double done = static_cast<double>(step) - static_cast<double>(first_step_) + 1.0;
    const double per_step = done > 1.0 ? elapsed / done : wall;
    const double eta = per_step * static_cast<double>(config_.steps - static_cast<long>(step));
    std::string shown;
    for (const auto& name : config_.progress_monitors)
      for (const auto& [n, v] : last_values_)
        if (n == name) shown += fmt::format("  {}={:.6g}", n, v);
    spdlog::info("step {}/{}  t={:.6g}  {:.3f} s/step  ETA {:.0f} s  iterations {}{}", step, config_.steps, time,
                 per_step, eta, iterations, shown);
  }

  // Restart files of step n: every node's state plus coordinator.state, in one folder.
  void checkpoint(std::uint32_t step, std::uint32_t last_iteration, double time) {
    const std::string dir = fmt::format("{}/restart/step-{:06d}", output_dir_, step);
    round(contract::CHECKPOINT, step, last_iteration, time, dir);
    std::filesystem::create_directories(dir);  // nodes on other machines write elsewhere
    // The case this state was computed under, for the restart to compare its own with.
    std::ifstream case_in(config_.case_file, std::ios::binary);
    const std::string case_text((std::istreambuf_iterator<char>(case_in)), std::istreambuf_iterator<char>());
    std::ofstream case_copy(dir + "/case.yaml", std::ios::binary);
    case_copy << case_text;
    if (!case_in || !case_copy.flush()) throw RunFailure(fmt::format("cannot copy {} into {}/case.yaml", config_.case_file, dir));
    std::ofstream state(dir + "/coordinator.state");
    // The time step, start time and this step's time too: a restart keeps t0 (the time
    // would jump) and the step unless allowed to change it (BDF2 and the GCL reach back to
    // the steps before); version 3 ends in the checksum of the lines before it, version 4
    // adds that of case.yaml, version 5 the time.
    const std::string text =
        fmt::format("partita-coordinator-state-5\nstep {}\ndt {:.17g}\nt0 {:.17g}\ncase {:016x}\ntime {:.17g}\n", step, config_.dt,
                    config_.t0, fnv1a64(case_text.data(), case_text.size()), time);
    state << text << fmt::format("check {:016x}\n", fnv1a64(text.data(), text.size()));
    if (!state.flush()) throw RunFailure(fmt::format("cannot write {}/coordinator.state", dir));
    spdlog::info("coordinator: restart files of step {} in {}", step, dir);
  }

  long restore(const std::string& dir) {
    std::ifstream file(dir + "/coordinator.state");
    const std::string whole((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    std::string body = whole;
    const bool checked = whole.rfind("partita-coordinator-state-3\n", 0) == 0 || whole.rfind("partita-coordinator-state-4\n", 0) == 0 ||
                         whole.rfind("partita-coordinator-state-5\n", 0) == 0;
    if (checked) {  // its last line: the checksum of the lines before
      const auto at = whole.rfind("check ");
      std::uint64_t stored = 0;
      if (at == std::string::npos || std::sscanf(whole.c_str() + at, "check %16" SCNx64, &stored) != 1 ||
          fnv1a64(whole.data(), at) != stored)
        throw RunFailure(fmt::format("{}/coordinator.state: checksum mismatch, the file was changed or damaged after it was written", dir));
      body = whole.substr(0, at);
    }
    std::istringstream in(body);
    std::string magic, key, dt_key, t0_key;
    long step = -1;
    double dt = 0, t0 = 0;
    const bool read = static_cast<bool>(in >> magic >> key >> step);
    const bool v5 = magic == "partita-coordinator-state-5";
    const bool v4 = magic == "partita-coordinator-state-4" || v5;
    const bool v2 = magic == "partita-coordinator-state-2" || magic == "partita-coordinator-state-3" || v4;
    std::string case_key, case_hash, time_key;
    double time = 0;
    if (!read || (!v2 && magic != "partita-coordinator-state-1") || key != "step" || step < 0 ||
        (v2 && !(in >> dt_key >> dt >> t0_key >> t0 && dt_key == "dt" && t0_key == "t0")) ||
        (v4 && !(in >> case_key >> case_hash && case_key == "case")) || (v5 && !(in >> time_key >> time && time_key == "time")))
      throw RunFailure(fmt::format("{}/coordinator.state is missing or not a Partita restart file", dir));
    if (!v5) time = t0 + static_cast<double>(step) * (v2 ? dt : config_.dt);
    const bool dt_allowed = allowed_on_restart("time.dt", allow_changed);
    if (v2 && dt != config_.dt && !dt_allowed)
      throw RunFailure(fmt::format("restart from {}: its steps were of {:.17g} s, the case's time.dt is {:.17g} s; a restart keeps the "
                                   "time step (BDF2 and the GCL reach back to the steps before): give time.dt {:.17g}, start afresh, "
                                   "or give --allow-changed time.dt (nodes with BDF2 then take one backward-Euler step)",
                                   dir, dt, config_.dt, dt));
    if (v2 && dt != config_.dt)
      spdlog::warn("coordinator: restart from {} with time.dt {:.17g} s in place of its {:.17g} s (allowed): the time goes on from "
                   "{:.17g} s; nodes with BDF2 or a second-order GCL take one backward-Euler step",
                   dir, config_.dt, dt, time);
    if (v2 && t0 != config_.t0)
      throw RunFailure(fmt::format("restart from {}: its run started at t0 = {:.17g} s, the case's time.t0 is {:.17g} s (the time would "
                                   "jump): give time.t0 {:.17g}",
                                   dir, t0, config_.t0, t0));
    if (v4) {
      try {
        check_restart_case(dir, std::stoull(case_hash, nullptr, 16), config_.case_file, allow_changed);
      } catch (const ConfigError& e) {
        throw RunFailure(e.what());
      }
    } else {
      spdlog::warn("coordinator: {} was written before restarts compared the case (state {}): the case's keys are not checked",
                   dir, magic);
    }
    if (step >= config_.steps)
      throw RunFailure(fmt::format("restart step {} is not before the case's last step {}", step, config_.steps));
    step_ = static_cast<std::uint32_t>(step);
    if (v2 && dt != config_.dt) base_step_ = step, base_time_ = time;  // else t0 + n dt as in one run, to the last bit
    round(contract::RESTORE, step_, 0, time, dir);
    spdlog::info("coordinator: restarted every node from step {} ({})", step, dir);
    return step + 1;
  }

 public:
  std::string restart_from;
  std::vector<std::string> allow_changed;  // case keys (or sections) a restart may change

 private:
  // The time of step n: from t0, or from the restart step's own time (the steps before a
  // restart that changed dt were of the old size).
  double time_of(long n) const { return base_time_ + static_cast<double>(n - base_step_) * config_.dt; }
  long base_step_ = 0;
  double base_time_ = 0;

  void drive() {
    base_step_ = 0, base_time_ = config_.t0;
    start_ = Clock::now();
    last_progress_ = start_ - std::chrono::hours(1);
    const long first = restart_from.empty() ? 0 : restore(restart_from);
    open_histories(first - 1);
    first_step_ = first;
    for (long n = first; n <= config_.steps; ++n) {
      const auto step_start = Clock::now();
      step_ = static_cast<std::uint32_t>(n);
      iteration_ = 0;
      const double time = time_of(n);
      auto reports = round(contract::ADVANCE, step_, 0, time);
      int count = 1;
      record_iteration(step_, 0, reports);
      if (config_.scheme == "implicit" && n > 0) {
        while (!converged(reports, count)) {
          if (count >= config_.convergence.max_iterations) {
            if (config_.convergence.fail_on_max)
              throw RunFailure(fmt::format("step {} did not converge in {} coupling iterations", n, count));
            spdlog::warn("coordinator: step {} not converged after {} coupling iterations; accepted", n, count);
            break;
          }
          iteration_ = static_cast<std::uint32_t>(count);
          reports = round(contract::ITERATE, step_, iteration_, time);
          record_iteration(step_, iteration_, reports);
          ++count;
        }
      }
      total_iterations_ += count;
      const double wall = seconds_since(step_start);
      note_slow_step(n, wall);
      record_step(step_, time, count, reports, wall);
      progress(step_, time, count, wall);
      // Every K-th step, the last one too: a run continues in legs (a case with more steps,
      // restarted from the last step of the one before).
      if (config_.checkpoint_every > 0 && n > 0 && (n % config_.checkpoint_every == 0 || n == config_.steps))
        checkpoint(step_, iteration_, time);
    }
  }

  void stop_all() {
    try {
      contract::StepCommand cmd;
      cmd.run_id(run_id_);
      cmd.sequence_number(++sequence_);
      cmd.action(contract::STOP);
      cmd.step(step_);
      cmd.iteration(iteration_);
      command_writer_.write(cmd);
      // Give the nodes a moment to take the STOP before this participant goes away.
      std::set<std::string> stopped = departed_;
      const auto deadline = Clock::now() + std::chrono::seconds(5);
      while (stopped.size() < nodes_.size() && Clock::now() < deadline) {
        for (auto& r : report_reader_.take_all())
          if (r.data.sequence_number() == sequence_ && nodes_.count(r.data.instance()) &&
              nodes_.at(r.data.instance()).prefix == r.writer_prefix)
            stopped.insert(r.data.instance());
        for (const auto& gone : session_.take_departed())
          for (const auto& [name, n] : nodes_)
            if (n.prefix == gone) stopped.insert(name);
        session_.wait(std::chrono::milliseconds(50));
      }
    } catch (const std::exception& e) {
      spdlog::warn("coordinator: while stopping the nodes: {}", e.what());
    }
    monitors_csv_.flush();
    iterations_csv_.flush();
    timings_csv_.flush();
  }

  RunConfig config_;
  std::string run_id_;
  std::string output_dir_;
  Session session_;
  Reader<contract::Participant> announce_reader_;
  Reader<contract::StepReport> report_reader_;
  Writer<contract::StepCommand> command_writer_;
  Writer<contract::RunPlan> plan_writer_;
  Writer<contract::Monitor> monitor_writer_;
  std::set<std::string> expected_;
  std::map<std::string, NodeState> nodes_;
  std::set<std::string> departed_;  // nodes whose participant is gone
  std::uint64_t sequence_ = 0;
  std::uint64_t dropped_reports_ = 0;  // reports from participants that did not announce the instance
  std::uint32_t step_ = 0, iteration_ = 0;
  long total_iterations_ = 0;
  long first_step_ = 0;
  Clock::time_point start_ = Clock::now(), last_progress_ = Clock::now();
  std::ofstream monitors_csv_, iterations_csv_, timings_csv_;
  std::map<std::string, double> compute_in_step_;  // solver seconds per node, summed over the step's iterations
  std::vector<std::string> monitor_columns_;
  std::string last_reporter_;   // of the last round
  double typical_step_ = 0.0;   // moving average of the steps' wall times (s)
  std::vector<std::string> clock_columns_;  // *_seconds monitors, written to timings.csv
  bool histories_started_ = false;          // the headers follow from the first reports
  std::map<std::string, std::string> existing_headers_;  // of histories a restart continues
  std::vector<std::pair<std::string, double>> last_values_;
};

}  // namespace
}  // namespace partita

int main(int argc, char** argv) {
  CLI::App app{"Partita lock-step coordinator"};
  std::string case_file, run_id, output = ".";
  partita::DdsOptions dds;
  app.add_option("--case", case_file, "case file (YAML)")->required()->check(CLI::ExistingFile);
  const CLI::Validator safe = partita::safe_name_validator();
  app.add_option("--run-id", run_id, "run id shared by every process of the run")->required()->check(safe);
  app.add_option("--output", output, "directory for monitors.csv, iterations.csv, timings.csv");
  app.add_option("--dds-profile", dds.profile_file, "Fast DDS XML profile file");
  app.add_option("--dds-profile-name", dds.profile_name, "participant profile name");
  app.add_option("--domain", dds.domain, "DDS domain id (default: derived from the run id)");
  bool check_only = false;
  std::string restart;
  app.add_option("--restart", restart, "restart folder (<output>/restart/step-NNNNNN) to continue a run from");
  std::vector<std::string> allow_changed;
  app.add_option("--allow-changed", allow_changed,
                 "with --restart: a case key (or section) that may differ from the checkpoint's case (repeatable)");
  app.add_flag("--check", check_only, "validate the case file and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  std::signal(SIGINT, partita::on_signal);
  std::signal(SIGTERM, partita::on_signal);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  dds.run_id = run_id;
  try {
    partita::RunConfig config = partita::read_run_config(case_file);
    if (check_only) return 0;
    partita::Coordinator coordinator(std::move(config), run_id, output, dds);
    coordinator.restart_from = restart;
    coordinator.allow_changed = allow_changed;
    return coordinator.run();
  } catch (const partita::ConfigError& e) {
    spdlog::error("coordinator: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("coordinator: {}", e.what());
    return 2;
  }
}
