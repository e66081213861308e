#include "cli.h"

#include <csignal>

#include "cli_view.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <vector>

#include "facet/core/errors.h"
#include "facet/core/io.h"

#ifndef FACET_VERSION
#define FACET_VERSION "dev"
#endif

namespace facet::cli {
namespace {

std::vector<std::pair<int, RegisterFn>>& registry() {
  static std::vector<std::pair<int, RegisterFn>> r;
  return r;
}

int g_exit_code = 0;

void write_report(const std::string& path, const json& report) {
  // The report may live in the command's output folder, which a failed run never created.
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  write_file_atomically(path, [&](std::ostream& out) { out << report.dump(2) << "\n"; });
}

/// The report may go into the output folder the command creates (`--report OUTDIR/report.json`):
/// then the nearest existing folder above it must be writable. Any other missing folder is refused.
void check_report_path(const CommonOptions& options) {
  const std::string& path = options.report_path;
  if (path.empty()) return;
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(path).parent_path();
  std::error_code ec;
  const bool into_output_dir = options.output_dir && !folder.empty() && !fs::exists(folder, ec) &&
                               folder.lexically_normal() == fs::path(*options.output_dir).lexically_normal();
  if (into_output_dir) check_output_dir(folder);
  else check_output_path(path);
}

}  // namespace

CommandRegistrar::CommandRegistrar(int order, RegisterFn fn) { registry().emplace_back(order, fn); }

void register_all_commands(CLI::App& app) {
  auto& r = registry();
  std::stable_sort(r.begin(), r.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [order, fn] : r) fn(app);
}

void add_common_options(CLI::App& sub, CommonOptions& options) {
  sub.add_option("--report", options.report_path, "Write a JSON report to this file");
  sub.add_flag("--quiet,-q", options.quiet, "No progress on stderr, no summary on stdout");
  sub.add_option("--threads", options.threads, "Worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  add_html_option(sub, options.html_path);
}

Progress stderr_progress(const std::string& command, const CommonOptions& options) {
  if (options.quiet) return Progress();
  struct State {
    std::mutex mutex;
    std::chrono::steady_clock::time_point last{};
    std::string last_phase;
  };
  auto state = std::make_shared<State>();
  return Progress([state, command](const std::string& phase, double fraction,
                                   const std::string& detail) {
    std::lock_guard<std::mutex> lock(state->mutex);
    auto now = std::chrono::steady_clock::now();
    bool new_phase = phase != state->last_phase;
    if (!new_phase && fraction < 1.0 && now - state->last < std::chrono::milliseconds(250)) return;
    state->last = now;
    state->last_phase = phase;
    std::string line = "facet " + command + ": " + phase;
    if (fraction >= 0) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " [%3.0f%%]", 100.0 * std::min(1.0, fraction));
      line += buf;
    }
    if (!detail.empty()) line += " " + detail;
    std::cerr << line << std::endl;
  });
}

void run(const std::string& command, const CommonOptions& options,
         const std::function<int(json& report)>& body) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  json report;
  report["command"] = command;
  report["facet_version"] = FACET_VERSION;
  Stopwatch clock;
  auto finish_report = [&](const std::string& status) {
    report["status"] = status;
    report["total_seconds"] = clock.seconds();
    report["peak_memory_mib"] = peak_memory_mib();
    if (!options.report_path.empty()) {
      write_report(options.report_path, report);
    }
  };
  try {
    check_report_path(options);
    check_result_page(command, options.html_path);
    int code = body(report);
    if (code == 0 && !options.html_path.empty()) write_result_page(options.html_path, report);
    if (!report.contains("status")) finish_report(code == 0 ? "ok" : "failed");
    else finish_report(report["status"].get<std::string>());
    g_exit_code = code;
  } catch (const SolverError& e) {
    std::cerr << "facet: error: " << e.what() << std::endl;
    report["reason"] = e.what();
    try {
      finish_report("failed");
    } catch (const std::exception& e2) {
      std::cerr << "facet: error: " << e2.what() << std::endl;
    }
    g_exit_code = 1;
  } catch (const InputError& e) {
    std::cerr << "facet: error: " << e.what() << std::endl;
    g_exit_code = 2;
  } catch (const IoError& e) {
    std::cerr << "facet: error: " << e.what() << std::endl;
    g_exit_code = 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "facet: error: out of memory" << std::endl;
    g_exit_code = 1;
  } catch (const std::exception& e) {
    std::cerr << "facet: error: internal error: " << e.what() << std::endl;
    g_exit_code = 1;
  }
}

void record_output(json& report, const std::filesystem::path& path) {
  report["files_written"].push_back(path.string());
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

void say(const CommonOptions& options, const std::string& line) {
  if (!options.quiet) std::cout << line << std::endl;
}

namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse(const fs::path& path, const std::string& problem) {
  throw InputError(path.string() + ": " + problem);
}

std::string mib(std::uintmax_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

/// Creates and removes a temporary file in `folder`: the only test of writability that is right
/// for every user and mount (access(2) says yes to root on a read-only mount).
void probe_writable(const fs::path& folder, const fs::path& named) {
  std::string tmpl = (folder / ".facet-write-probe-XXXXXX").string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) {
    const int err = errno;
    refuse(named, "cannot write into the folder " + folder.string() + " (" + std::strerror(err) + ")");
  }
  ::close(fd);
  ::unlink(tmpl.c_str());
}

void check_space(const fs::path& folder, const fs::path& named, std::uintmax_t estimated_bytes) {
  if (estimated_bytes == 0) return;
  std::error_code ec;
  const fs::space_info info = fs::space(folder, ec);
  if (ec) return;  // the file system does not say; writing will find out
  if (info.available < estimated_bytes)
    refuse(named, "too little free space: " + mib(info.available) + " free in " + folder.string() +
                      ", about " + mib(estimated_bytes) + " needed");
}

}  // namespace

void check_output_path(const fs::path& path, std::uintmax_t estimated_bytes) {
  if (path.empty()) return;
  std::error_code ec;
  if (fs::is_directory(path, ec)) refuse(path, "is a folder; expected a file name");
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::exists(folder, ec)) refuse(path, "the folder " + folder.string() + " does not exist");
  if (!fs::is_directory(folder, ec)) refuse(path, folder.string() + " is a file, not a folder");
  probe_writable(folder, path);
  check_space(folder, path, estimated_bytes);
}

void check_output_dir(const fs::path& dir, std::uintmax_t estimated_bytes) {
  if (dir.empty()) return;
  std::error_code ec;
  fs::path existing = dir;
  while (!existing.empty() && !fs::exists(existing, ec)) {
    const fs::path parent = existing.has_parent_path() ? existing.parent_path() : fs::path(".");
    existing = parent == existing ? fs::path() : parent;
  }
  if (existing.empty()) existing = ".";
  if (!fs::is_directory(existing, ec)) {
    if (existing == dir) refuse(dir, "is a file; expected a folder");
    refuse(dir, existing.string() + " is a file, not a folder");
  }
  probe_writable(existing, dir);
  check_space(existing, dir, estimated_bytes);
}

void check_outputs(const std::vector<std::string>& files, const std::vector<std::string>& dirs,
                   const std::string& input) {
  std::uintmax_t estimate = 1u << 20;
  std::error_code ec;
  if (!input.empty()) {
    const std::uintmax_t size = fs::file_size(input, ec);
    if (!ec) estimate += 4 * size;
  }
  for (const std::string& f : files) check_output_path(f, f.empty() ? 0 : estimate);
  for (const std::string& d : dirs) check_output_dir(d, d.empty() ? 0 : estimate);
}

void PendingOutputs::add(fs::path path, std::string text) {
  files_.emplace_back(std::move(path), std::move(text));
}

void PendingOutputs::write_all(json& report) const {
  for (const auto& [path, text] : files_) {
    write_text(path, text);
    record_output(report, path);
  }
}

std::string accepted_defects_line(const FabricationReport& fabrication) {
  long total = 0;
  std::string list;
  for (const FabricationCondition& c : fabrication.conditions) {
    if (c.pass() || !c.allowed) continue;
    total += c.count;
    list += (list.empty() ? "" : ", ") + c.name + " (" + std::to_string(c.count) + " " + c.element_kind +
            (c.count == 1 ? "" : "s") + ")";
  }
  if (total == 0) return "";
  return std::to_string(total) + (total == 1 ? " defect accepted: " : " defects accepted: ") + list;
}

int conclude_fabrication(const FabricationReport& fabrication, const PendingOutputs& outputs,
                         bool keep_partial, const std::string& subject, const CommonOptions& common,
                         json& report) {
  report["fabrication"] = fabrication.to_json();
  if (fabrication.buildable()) {
    outputs.write_all(report);
    const std::string accepted = accepted_defects_line(fabrication);
    if (!accepted.empty()) say(common, "  " + accepted);
    return 0;
  }
  const std::string reason = fabrication.summary();
  std::cerr << "facet: error: " << subject << ": " << reason << std::endl;
  report["status"] = "not_buildable";
  report["reason"] = reason;
  if (keep_partial) {
    outputs.write_all(report);
    report["partial"] = true;
  }
  return 1;
}

int exit_code() { return g_exit_code; }

namespace {
extern "C" void set_sigint_flag(int) { SigintGuard::flag().store(true); }
}  // namespace

std::atomic<bool>& SigintGuard::flag() {
  static std::atomic<bool> interrupted{false};
  return interrupted;
}

SigintGuard::SigintGuard() {
  flag().store(false);
  previous_ = std::signal(SIGINT, set_sigint_flag);
}

SigintGuard::~SigintGuard() { std::signal(SIGINT, previous_); }

}  // namespace facet::cli
