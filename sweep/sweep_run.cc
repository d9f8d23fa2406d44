#include "sweep/sweep_run.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

extern char** environ;

namespace cosim::sweep {

namespace fs = std::filesystem;

namespace {

double Now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {};
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string Trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<std::string> SplitCsv(const std::string& line) { return SplitCsvLine(line); }

std::string CaseDir(const std::string& out, int index) { return (fs::path(out) / CaseName(index)).string(); }

std::string ParamLines(const SweepSpec& spec, int index) {
  std::string s;
  for (size_t i = 0; i < spec.parameters.size(); ++i)
    s += "param " + spec.parameters[i].name + "=" + spec.cases[index][i] + "\n";
  return s;
}

// The MPI launcher's variables: a case must not believe it is one rank of a parallel job.
bool IsLauncherVariable(const char* kv) {
  for (const char* p : {"OMPI_", "PMIX_", "PMI_", "OPAL_", "HYDRA_", "MPI_LOCALNRANKS=", "MPI_LOCALRANKID=",
                        "I_MPI_", "MPIR_"})
    if (!std::strncmp(kv, p, std::strlen(p))) return true;
  return false;
}

std::string Label(const SweepSpec& spec, int index) {
  std::string s;
  for (size_t i = 0; i < spec.parameters.size(); ++i)
    s += (i ? ", " : "") + spec.parameters[i].name + "=" + spec.cases[index][i];
  return s;
}

std::string Quote(const std::string& s) {  // for bash
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

}  // namespace

void WriteAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw SweepError("cannot write " + tmp);
    f << text;
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw SweepError("cannot write " + tmp + " (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw SweepError("cannot rename " + tmp + " to " + path + ": " + std::strerror(errno));
  }
}

std::string SelfExe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw SweepError("cannot find the cosim executable (/proc/self/exe): " + ec.message());
  return p.string();
}

void PrepareCase(const SweepSpec& spec, const std::string& out_dir, int index) {
  const std::string dir = CaseDir(out_dir, index);
  std::error_code ec;
  if (fs::exists(dir, ec)) fs::remove_all(dir, ec);  // a case that did not finish: start afresh
  if (ec) throw SweepError("cannot clear " + dir + ": " + ec.message());
  fs::create_directories(dir, ec);
  if (ec) throw SweepError("cannot create " + dir + ": " + ec.message());
  WriteAtomically((fs::path(dir) / fs::path(spec.base).filename()).string(), CaseInput(spec, index));
  std::string csv = "case";
  for (const Parameter& p : spec.parameters) csv += "," + p.name;
  csv += "\n" + CaseName(index);
  for (const std::string& v : spec.cases[index]) csv += "," + v;
  WriteAtomically((fs::path(dir) / "parameters.csv").string(), csv + "\n");
}

bool CaseDone(const SweepSpec& spec, const std::string& out_dir, int index, bool retry_failed,
              CaseResult* recorded) {
  const std::string marker = (fs::path(CaseDir(out_dir, index)) / "DONE").string();
  std::error_code ec;
  if (!fs::exists(marker, ec)) return false;
  const std::string text = ReadAll(marker);
  std::istringstream in(text);
  std::string line, params;
  CaseResult r;
  r.index = index;
  r.skipped = true;
  while (std::getline(in, line)) {
    if (!line.compare(0, 5, "exit ")) r.exit_code = std::atoi(line.c_str() + 5);
    else if (!line.compare(0, 7, "wall_s ")) r.wall_s = std::atof(line.c_str() + 7);
    else if (!line.compare(0, 5, "rank ")) r.rank = std::atoi(line.c_str() + 5);
    else if (!line.compare(0, 6, "param ")) params += line + "\n";
  }
  if (params != ParamLines(spec, index))
    throw SweepError(marker + ": this case was run with other parameter values (" + Trim(params) +
                     ") than the sweep file " + spec.path + " gives now (" + Trim(ParamLines(spec, index)) +
                     "): use another --out folder for a changed sweep");
  if (recorded) *recorded = r;
  return !(retry_failed && r.exit_code != 0);
}

std::vector<std::string> CaseCommand(const SweepSpec& spec, const std::string& exe, const std::string& out_dir,
                                     int index) {
  const std::string dir = CaseDir(out_dir, index);
  const std::string input = (fs::path(dir) / fs::path(spec.base).filename()).string();
  std::vector<std::string> argv = {exe};
  if (spec.base_kind == "problem" || spec.base_kind == "feb") argv.insert(argv.end(), {"run", input, "--out", dir, "--quiet"});
  else if (spec.base_kind == "experiment") argv.insert(argv.end(), {"experiment", "run", input, "--out", dir});
  else argv.insert(argv.end(), {"trial", "run", input, "--out", dir, "--quiet"});
  argv.insert(argv.end(), spec.extra_args.begin(), spec.extra_args.end());
  return argv;
}

CaseProcess::CaseProcess(const SweepSpec& spec, const RunOptions& options, int index)
    : spec_(spec), options_(options) {
  result_.index = index;
  result_.rank = options.rank;
  PrepareCase(spec, options.out_dir, index);
  const std::string exe = options.exe.empty() ? SelfExe() : options.exe;
  const std::vector<std::string> args = CaseCommand(spec, exe, options.out_dir, index);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> env_store;
  for (char** e = environ; *e; ++e) {
    if (IsLauncherVariable(*e)) continue;
    if (spec.threads > 0 && !std::strncmp(*e, "OMP_NUM_THREADS=", 16)) continue;
    env_store.push_back(*e);
  }
  if (spec.threads > 0) env_store.push_back("OMP_NUM_THREADS=" + std::to_string(spec.threads));
  std::vector<char*> envp;
  for (const std::string& s : env_store) envp.push_back(const_cast<char*>(s.c_str()));
  envp.push_back(nullptr);
  const std::string log = (fs::path(CaseDir(options.out_dir, index)) / "log.txt").string();
  {  // the command line first, so that a case can be rerun by hand
    std::ofstream f(log);
    if (!f) throw SweepError("cannot write " + log);
    f << "#";
    for (const std::string& a : args) f << " " << a;
    f << "\n";
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw SweepError("cannot start " + exe + " for " + CaseName(index) + ": " + std::strerror(rc));
  pid_ = pid;
  start_ = Now();
}

CaseProcess::~CaseProcess() {
  if (!done_ && pid_ > 0) {  // an exception elsewhere: do not leave the child behind
    ::kill(pid_, SIGTERM);
    int st = 0;
    ::waitpid(pid_, &st, 0);
  }
}

void CaseProcess::Finish(int status) {
  done_ = true;
  result_.wall_s = Now() - start_;
  if (WIFEXITED(status)) result_.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) result_.exit_code = 128 + WTERMSIG(status);
  char wall[64];
  std::snprintf(wall, sizeof wall, "%.3f", result_.wall_s);
  const std::string dir = CaseDir(options_.out_dir, result_.index);
  WriteAtomically((fs::path(dir) / "DONE").string(),
                  "exit " + std::to_string(result_.exit_code) + "\nwall_s " + wall + "\nrank " +
                      std::to_string(result_.rank) + "\n" + ParamLines(spec_, result_.index));
}

bool CaseProcess::Poll() {
  if (done_) return true;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    Finish(st);
    return true;
  }
  if (spec_.timeout_s > 0 && Now() - start_ > spec_.timeout_s) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &st, 0);
    Finish(st);
    return true;
  }
  return false;
}

void CaseProcess::Wait() {
  while (!Poll()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

namespace {
void Report(const SweepSpec& spec, const RunOptions& o, const CaseResult& r) {
  if (o.quiet) return;
  if (r.skipped)
    std::printf("cosim sweep: %s [%s]: done earlier (exit %d), skipped\n", CaseName(r.index).c_str(),
                Label(spec, r.index).c_str(), r.exit_code);
  else
    std::printf("cosim sweep: %s [%s]: exit %d, %.2f s (rank %d)%s\n", CaseName(r.index).c_str(),
                Label(spec, r.index).c_str(), r.exit_code, r.wall_s, r.rank,
                r.exit_code ? ", see its log.txt" : "");
  std::fflush(stdout);
}
}  // namespace

CaseResult RunCase(const SweepSpec& spec, const RunOptions& options, int index) {
  CaseResult r;
  if (CaseDone(spec, options.out_dir, index, options.retry_failed, &r)) {
    Report(spec, options, r);
    return r;
  }
  CaseProcess p(spec, options, index);
  p.Wait();
  Report(spec, options, p.result());
  return p.result();
}

std::vector<CaseResult> RunSweep(const SweepSpec& spec, const RunOptions& options) {
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw SweepError("cannot create " + options.out_dir + ": " + ec.message());
  const int n = static_cast<int>(spec.cases.size());
  std::vector<CaseResult> results(n);
  std::vector<int> todo;
  for (int i = 0; i < n; ++i) {
    if (CaseDone(spec, options.out_dir, i, options.retry_failed, &results[i])) Report(spec, options, results[i]);
    else todo.push_back(i);
  }
  std::vector<std::unique_ptr<CaseProcess>> running;
  size_t next = 0;
  const int jobs = std::max(1, options.jobs);
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs)
      running.push_back(std::make_unique<CaseProcess>(spec, options, todo[next++]));
    bool any = false;
    for (size_t k = 0; k < running.size();) {
      if (running[k]->Poll()) {
        results[running[k]->result().index] = running[k]->result();
        Report(spec, options, running[k]->result());
        running.erase(running.begin() + static_cast<long>(k));
        any = true;
      } else {
        ++k;
      }
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return results;
}

std::string ReadOutputValue(const Output& o, const std::string& case_dir) {
  const std::string path = (fs::path(case_dir) / o.file).string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw SweepError(path + ": no such output file (output '" + o.name + "')");
  const std::string text = ReadAll(path);
  if (!o.after.empty()) {
    const size_t at = text.find(o.after);
    if (at == std::string::npos)
      throw SweepError(path + ": the text '" + o.after + "' does not occur (output '" + o.name + "')");
    for (size_t i = at + o.after.size(); i < text.size(); ++i) {
      const char c = text[i];
      if (c == '\n' && i > at + o.after.size() + 200) break;
      if ((c >= '0' && c <= '9') || ((c == '-' || c == '+' || c == '.') && i + 1 < text.size() &&
                                     ((text[i + 1] >= '0' && text[i + 1] <= '9') || text[i + 1] == '.'))) {
        char* end = nullptr;
        std::strtod(text.c_str() + i, &end);
        if (end > text.c_str() + i) return text.substr(i, static_cast<size_t>(end - (text.c_str() + i)));
      }
    }
    throw SweepError(path + ": no number after '" + o.after + "' (output '" + o.name + "')");
  }
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    if (header.empty()) header = SplitCsv(line);
    else {
      rows.push_back(SplitCsv(line));
      lines.push_back(ln);
    }
  }
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    std::string have;
    for (const std::string& h : header) have += (have.empty() ? "" : ", ") + h;
    throw SweepError(path + ": no column '" + name + "' (output '" + o.name + "'; columns: " + have + ")");
  };
  const int c = column(o.column);
  if (rows.empty()) throw SweepError(path + ": no data rows (output '" + o.name + "')");
  auto cell = [&](size_t r) -> std::string {
    if (static_cast<int>(rows[r].size()) <= c)
      throw SweepError(path + ":" + std::to_string(lines[r]) + ": the row has no column '" + o.column + "'");
    return rows[r][c];
  };
  auto number = [&](size_t r, int col) {
    const std::string v = col == c ? cell(r) : (static_cast<int>(rows[r].size()) > col ? rows[r][col] : "");
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end || !std::isfinite(d))
      throw SweepError(path + ":" + std::to_string(lines[r]) + ": column '" + header[col] +
                       "': not a number '" + v + "'");
    return d;
  };
  if (!o.reduce.empty()) {
    double acc = o.reduce == "min" ? INFINITY : o.reduce == "max" ? -INFINITY : 0.0;
    for (size_t r = 0; r < rows.size(); ++r) {
      const double v = number(r, c);
      if (o.reduce == "min") acc = std::min(acc, v);
      else if (o.reduce == "max") acc = std::max(acc, v);
      else acc += v;
    }
    if (o.reduce == "mean") acc /= double(rows.size());
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", acc);
    return b;
  }
  if (!o.where_column.empty()) {
    const int wc = column(o.where_column);
    size_t best = 0;
    double bd = INFINITY;
    for (size_t r = 0; r < rows.size(); ++r) {
      const double d = std::abs(number(r, wc) - o.where_value);
      if (d < bd) bd = d, best = r;
    }
    if (bd > 1e-9 * std::max(1.0, std::abs(o.where_value)))
      throw SweepError(path + ": no row with " + o.where_column + " = " + Trim(std::to_string(o.where_value)) +
                       " (output '" + o.name + "')");
    return cell(best);
  }
  if (o.row == "last") return cell(rows.size() - 1);
  if (o.row == "first") return cell(0);
  const long k = std::strtol(o.row.c_str(), nullptr, 10);
  if (k > static_cast<long>(rows.size()))
    throw SweepError(path + ": row " + o.row + " asked, the file has " + std::to_string(rows.size()) +
                     " data rows (output '" + o.name + "')");
  return cell(static_cast<size_t>(k - 1));
}

MergeReport MergeSummary(const SweepSpec& spec, const std::string& out_dir, std::vector<std::string>* warnings) {
  MergeReport rep;
  rep.cases = static_cast<int>(spec.cases.size());
  std::string csv = "case";
  for (const Parameter& p : spec.parameters) csv += "," + p.name;
  csv += ",status";
  for (const Output& o : spec.outputs) csv += "," + o.name;
  csv += "\n";
  for (int i = 0; i < rep.cases; ++i) {
    CaseResult r;
    const bool done = CaseDone(spec, out_dir, i, false, &r);
    csv += CaseName(i);
    for (const std::string& v : spec.cases[i]) csv += "," + v;
    csv += "," + (done ? std::to_string(r.exit_code) : std::string());
    if (!done) {
      ++rep.missing;
      rep.missing_cases.push_back(i);
    } else if (r.exit_code != 0) {
      ++rep.failed;
      rep.failed_cases.push_back(i);
    } else {
      ++rep.finished;
    }
    for (const Output& o : spec.outputs) {
      std::string v;
      if (done) {
        try {
          v = ReadOutputValue(o, CaseDir(out_dir, i));
        } catch (const SweepError& e) {
          // a failed case's missing outputs are expected (its status says so)
          if (warnings && r.exit_code == 0) warnings->push_back(CaseName(i) + ": " + e.what());
        }
      }
      csv += "," + v;
    }
    csv += "\n";
  }
  rep.path = (fs::path(out_dir) / "summary.csv").string();
  WriteAtomically(rep.path, csv);
  return rep;
}

std::vector<std::string> WriteSlurmScripts(const SweepSpec& spec, const std::string& out_dir,
                                           const std::string& exe, const std::vector<std::string>& sbatch_options,
                                           int max_parallel) {
  const std::string out = fs::absolute(out_dir).lexically_normal().string();
  const std::string sweep = fs::absolute(spec.path).lexically_normal().string();
  std::error_code ec;
  fs::create_directories(fs::path(out) / "slurm", ec);
  if (ec) throw SweepError("cannot create " + out + "/slurm: " + ec.message());
  const int n = static_cast<int>(spec.cases.size());
  for (int i = 0; i < n; ++i)
    if (!CaseDone(spec, out, i, false)) PrepareCase(spec, out, i);
  std::string extra;
  for (const std::string& o : sbatch_options) extra += "#SBATCH " + o + "\n";
  const std::string name = spec.name.empty() ? "sweep" : spec.name;
  std::string array = "0-" + std::to_string(n - 1);
  if (max_parallel > 0) array += "%" + std::to_string(max_parallel);
  std::ostringstream a;
  a << "#!/bin/bash\n"
    << "# cosim sweep as a Slurm job array: task i runs case i of " << sweep << "\n"
    << "# (written by `cosim sweep --slurm`; submit with " << out << "/submit.sh, or\n"
    << "#  sbatch " << out << "/sweep.sbatch, then sbatch --dependency=afterany:JOBID " << out
    << "/merge.sbatch).\n"
    << "# A task whose case has finished already (its DONE marker) returns at once.\n"
    << "#SBATCH --job-name=cosim-" << name << "\n"
    << "#SBATCH --array=" << array << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << (spec.threads > 0 ? spec.threads : 1) << "\n"
    << "#SBATCH --output=" << out << "/slurm/case_%a.out\n"
    << extra << "set -euo pipefail\n"
    << ": \"${SLURM_ARRAY_TASK_ID:?run by sbatch as a job array (or set SLURM_ARRAY_TASK_ID by hand)}\"\n"
    << "exec " << Quote(exe) << " sweep " << Quote(sweep) << " --out " << Quote(out)
    << " --case \"$SLURM_ARRAY_TASK_ID\"\n";
  std::ostringstream m;
  m << "#!/bin/bash\n"
    << "# The merge step of the cosim sweep " << sweep << ": summary.csv from every case folder.\n"
    << "# Exit 0 when every case finished with exit 0, 3 when some failed or are missing.\n"
    << "#SBATCH --job-name=cosim-" << name << "-merge\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --output=" << out << "/slurm/merge.out\n"
    << extra << "set -euo pipefail\n"
    << "exec " << Quote(exe) << " sweep " << Quote(sweep) << " --out " << Quote(out) << " --merge\n";
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Submits the cosim sweep " << sweep << ": the job array, then the merge once every task ended.\n"
    << "set -euo pipefail\n"
    << "jid=$(sbatch --parsable " << Quote(out + "/sweep.sbatch") << ")\n"
    << "jid=${jid%%;*}\n"
    << "mid=$(sbatch --parsable --dependency=afterany:\"$jid\" " << Quote(out + "/merge.sbatch") << ")\n"
    << "echo \"cosim sweep: job array $jid (" << n << " cases), merge job ${mid%%;*}: " << out
    << "/summary.csv\"\n";
  const std::vector<std::pair<std::string, std::string>> files = {
      {out + "/sweep.sbatch", a.str()}, {out + "/merge.sbatch", m.str()}, {out + "/submit.sh", s.str()}};
  std::vector<std::string> paths;
  for (const auto& [p, text] : files) {
    WriteAtomically(p, text);
    ::chmod(p.c_str(), 0755);
    paths.push_back(p);
  }
  return paths;
}

}  // namespace cosim::sweep
