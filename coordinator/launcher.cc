#include "coordinator/launcher.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "common/hash.h"
#include "coordinator/process.h"
#include "coordinator/sweep.h"

namespace copo::coordinator {
namespace {

namespace fs = std::filesystem;

std::string Absolute(const std::string& path) {
  return fs::absolute(path).lexically_normal().string();
}

// A name Slurm and Kubernetes both take: lower-case letters, digits and '-'.
std::string JobName(const ClusterPlan& plan) {
  std::string name = "copo-";
  for (unsigned char c : plan.name) {
    if (std::isalnum(c))
      name.push_back(static_cast<char>(std::tolower(c)));
    else if (name.back() != '-')
      name.push_back('-');
  }
  if (name.back() == '-') name.pop_back();
  // The results folder tells apart two runs of one experiment in different folders.
  Fnv1a h;
  h.Bytes(plan.results.data(), plan.results.size());
  char tag[9];
  std::snprintf(tag, sizeof tag, "%08llx", static_cast<unsigned long long>(h.digest() >> 32));
  return name.substr(0, 40) + "-" + tag;
}

std::string ShellLine(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& a : argv) {
    if (!line.empty()) line.push_back(' ');
    line.append(ShellQuote(a));
  }
  return line;
}

// The trials that still need training: not done, and (slurm) not queued already.
std::vector<size_t> Unfinished(const ClusterPlan& plan, const std::set<std::string>& queued) {
  std::vector<size_t> todo;
  for (size_t i = 0; i < plan.trials.size(); ++i) {
    const SweepTrial& t = plan.trials[i];
    if (StepsDone(t.out) >= t.steps || queued.count(Absolute(t.out))) continue;
    todo.push_back(i);
  }
  return todo;
}

int CpusPerTrial(const ClusterPlan& plan, const std::vector<size_t>& todo) {
  int cpus = 1;
  for (size_t i : todo)
    cpus = std::max(cpus, plan.trials[i].learner_threads + plan.trials[i].workers);
  return cpus;
}

std::string SlurmDir(const ClusterPlan& plan) { return plan.results + "/slurm"; }

// The array: task k trains trial todo[k], resuming it when its folder has one started.
std::string ArrayScript(const ClusterPlan& plan, const std::vector<size_t>& todo,
                        const LaunchOptions& opt, const std::string& token) {
  const std::string copo = ExecutableDir() + "/copo";
  const std::string dir = SlurmDir(plan);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# copo: the trials of " << plan.name << " not yet done, one per array task;\n"
    << "# submitted by: " << plan.command << "\n"
    << "#SBATCH --job-name=" << JobName(plan) << "\n"
    << "#SBATCH --array=0-" << todo.size() - 1;
  if (opt.max_concurrent > 0) s << "%" << opt.max_concurrent;
  s << "\n"
    << "#SBATCH --nodes=1\n#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << CpusPerTrial(plan, todo) << "\n"
    << "#SBATCH --time=" << opt.time_limit << "\n"
    << "#SBATCH --requeue\n#SBATCH --open-mode=append\n#SBATCH --signal=B:USR1@300\n"
    << "#SBATCH --output=" << dir << "/task-%A_%a.out\n";
  if (!opt.partition.empty()) s << "#SBATCH --partition=" << opt.partition << "\n";
  for (const auto& a : opt.slurm_args) s << "#SBATCH " << a << "\n";
  s << "set -u\n"
    << "# The folder the submission wrote this marker into must be the one this node sees.\n"
    << "marker=" << ShellQuote(dir + "/marker-" + token) << "\n"
    << "if [ \"$(cat \"$marker\" 2> /dev/null)\" != " << token << " ]; then\n"
    << "  echo \"copo: $(hostname) does not see $marker: the results folder must be on storage "
       "every node mounts at the same path\" >&2\n"
    << "  exit 2\nfi\n"
    << "case \"${SLURM_ARRAY_TASK_ID:-}\" in\n";
  for (size_t k = 0; k < todo.size(); ++k) {
    TrainOptions t = plan.trials[todo[k]];
    t.out = Absolute(t.out);
    s << "  " << k << ") out=" << ShellQuote(t.out) << "; cmd=(" << ShellLine(TrainArgv(t, copo))
      << ") ;;  # " << t.label << "\n";
  }
  s << "  *) echo \"copo: no trial for array task ${SLURM_ARRAY_TASK_ID:-?}\" >&2; exit 2 ;;\n"
    << "esac\n"
    << "mkdir -p \"$out\"\n"
    << "[ -e \"$out/params.txtpb\" ] && cmd+=(--resume)\n"
    << "echo \"copo: task $SLURM_ARRAY_TASK_ID on $(hostname): $out${SLURM_RESTART_COUNT:+, "
       "restart $SLURM_RESTART_COUNT}\"\n"
    << "\"${cmd[@]}\" >> \"$out/train.log\" 2>&1 &\n"
    << "child=$!\n"
    << "# Shortly before the time limit (USR1): the trial stops at its checkpoint (exit 7) and\n"
    << "# the task is requeued; the next run resumes it. A requeue or cancel (TERM) stops it\n"
    << "# the same way.\n"
    << "requeue=0\n"
    << "trap 'requeue=1; echo \"copo: time limit near; requeueing\"; kill -TERM \"$child\" 2> "
       "/dev/null || true' USR1\n"
    << "trap 'kill -TERM \"$child\" 2> /dev/null || true' TERM\n"
    << "rc=0\n"
    << "while :; do\n"
    << "  wait \"$child\" && rc=0 || rc=$?\n"
    << "  kill -0 \"$child\" 2> /dev/null || break\n"
    << "done\n"
    << "echo \"copo: the trial exited with $rc\"\n"
    << "if [ \"$requeue\" = 1 ] && [ \"$rc\" = 7 ]; then\n"
    << "  scontrol requeue \"$SLURM_JOB_ID\" && exit 0\n"
    << "fi\n"
    << "exit \"$rc\"\n";
  return s.str();
}

std::string ReportScript(const ClusterPlan& plan, const LaunchOptions& opt) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# copo: tests the populations of " << plan.name
    << " and writes the report, once the trials' array has ended (afterany)\n"
    << "#SBATCH --job-name=" << JobName(plan) << "-report\n"
    << "#SBATCH --nodes=1\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --time=" << opt.time_limit << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --output=" << SlurmDir(plan) << "/report-%j.out\n";
  if (!opt.partition.empty()) s << "#SBATCH --partition=" << opt.partition << "\n";
  std::vector<std::string> argv = {ExecutableDir() + "/copo"};
  argv.insert(argv.end(), plan.report_args.begin(), plan.report_args.end());
  s << "exec " << ShellLine(argv) << "\n";
  return s.str();
}

Status WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
  if (!f) return Status::IoError("cannot write " + path);
  return Status::Ok();
}

std::string LastLine(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

// Trial folders of this plan's array tasks that Slurm still holds (pending, running,
// requeued): from squeue and the map each submission left in RESULTS/slurm/.
std::set<std::string> QueuedTrials(const ClusterPlan& plan) {
  std::set<std::string> queued;
  const CommandResult q =
      RunCommand({"squeue", "-h", "-r", "--name=" + JobName(plan), "-o", "%F %K"});
  if (q.code != 0) return queued;
  std::istringstream in(q.out);
  std::string array, task;
  std::map<std::string, std::map<std::string, std::string>> maps;
  while (in >> array >> task) {
    if (!maps.count(array)) {
      std::ifstream f(SlurmDir(plan) + "/array-" + array + ".trials");
      std::string k, out;
      while (f >> k >> out) maps[array][k] = out;
    }
    if (maps[array].count(task)) queued.insert(maps[array][task]);
  }
  return queued;
}

}  // namespace

const std::vector<std::string>& LauncherNames() {
  static const std::vector<std::string> names = {"local", "slurm", "k8s"};
  return names;
}

Status LaunchOnSlurm(const ClusterPlan& p, const LaunchOptions& opt, bool dry_run) {
  ClusterPlan plan = p;
  plan.results = Absolute(plan.results);
  const bool have_sbatch = !FindOnPath("sbatch").empty();
  if (!dry_run && !have_sbatch)
    return Status::NotFound(
        "--launcher slurm: sbatch is not on PATH (run this on a Slurm login node)");
  const std::set<std::string> queued = dry_run ? std::set<std::string>() : QueuedTrials(plan);
  const std::vector<size_t> todo = Unfinished(plan, queued);
  const std::string dir = SlurmDir(plan);
  std::random_device rd;
  char token[17];
  std::snprintf(token, sizeof token, "%08x%08x", rd(), rd());
  const std::string array = ArrayScript(plan, todo, opt, token);
  const std::string report = ReportScript(plan, opt);
  std::printf(
      "%zu of %zu trials to train%s\n", todo.size(), plan.trials.size(),
      queued.empty() ? "" : (", " + std::to_string(queued.size()) + " queued already").c_str());
  if (dry_run) {
    if (!todo.empty())
      std::printf("# ---- %s/array.sbatch (sbatch)\n%s", dir.c_str(), array.c_str());
    std::printf("# ---- %s/report.sbatch (sbatch%s)\n%s", dir.c_str(),
                todo.empty() ? "" : " --dependency=afterany:<the array's job id>", report.c_str());
    return Status::Ok();
  }
  if (todo.empty() && !queued.empty()) {
    std::printf("every unfinished trial is queued already; nothing to submit\n");
    return Status::Ok();
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::IoError("cannot create " + dir + ": " + ec.message());
  const std::string array_path = dir + "/array.sbatch", report_path = dir + "/report.sbatch";
  const std::string marker = dir + "/marker-" + token;
  for (const auto& [path, text] : {std::pair{array_path, array}, std::pair{report_path, report},
                                   std::pair{marker, std::string(token) + "\n"}})
    if (Status s = WriteFile(path, text); !s.ok()) return s;
  auto partition = [&] {
    return opt.partition.empty() ? std::vector<std::string>{}
                                 : std::vector<std::string>{"--partition=" + opt.partition};
  };
  if (!todo.empty()) {
    // Slurm judges the script (a partition it does not know, limits) without running it.
    CommandResult t = RunCommand({"sbatch", "--test-only", array_path});
    if (t.code != 0) {
      fs::remove(marker, ec);
      return Status::Invalid("sbatch refused the trials' array: " + LastLine(t.err + t.out));
    }
    // A node must see the folder this command writes to: one step reads the marker back.
    std::vector<std::string> check = {
        "srun",   "--nodes=1", "--ntasks=1", "--time=2", "--job-name=" + JobName(plan) + "-check",
        "--quiet"};
    for (const auto& a : partition()) check.push_back(a);
    check.insert(check.end(), {"cat", marker});
    const CommandResult c = RunCommand(check);
    if (c.code != 0 || LastLine(c.out) != token) {
      fs::remove(marker, ec);
      return Status::Refused("the results folder " + plan.results +
                             " is not on storage the nodes share: a node could not read " + marker +
                             (c.err.empty() ? "" : " (" + LastLine(c.err) + ")") +
                             "; put it on a shared filesystem mounted at the same path");
    }
  }
  std::string array_id;
  if (!todo.empty()) {
    const CommandResult r = RunCommand({"sbatch", "--parsable", array_path});
    array_id = LastLine(r.out).substr(0, LastLine(r.out).find(';'));
    if (r.code != 0 || array_id.empty())
      return Status::Invalid("sbatch refused the trials' array: " + LastLine(r.err + r.out));
    std::ostringstream map;
    for (size_t k = 0; k < todo.size(); ++k)
      map << k << " " << Absolute(plan.trials[todo[k]].out) << "\n";
    if (Status s = WriteFile(dir + "/array-" + array_id + ".trials", map.str()); !s.ok()) return s;
    std::printf("submitted %zu trials as job array %s%s\n", todo.size(), array_id.c_str(),
                opt.max_concurrent > 0
                    ? (" (at most " + std::to_string(opt.max_concurrent) + " at once)").c_str()
                    : "");
    for (size_t k = 0; k < todo.size(); ++k)
      std::printf("  %s_%zu: %s\n", array_id.c_str(), k, plan.trials[todo[k]].label.c_str());
  }
  std::vector<std::string> report_cmd = {"sbatch", "--parsable"};
  if (!array_id.empty()) report_cmd.push_back("--dependency=afterany:" + array_id);
  report_cmd.push_back(report_path);
  const CommandResult r = RunCommand(report_cmd);
  const std::string report_id = LastLine(r.out).substr(0, LastLine(r.out).find(';'));
  if (r.code != 0 || report_id.empty())
    return Status::Invalid("sbatch refused the report job: " + LastLine(r.err + r.out));
  std::printf(
      "the report follows as job %s (%s/report-%s.out); run the same command again to "
      "submit what is missing or failed\n",
      report_id.c_str(), dir.c_str(), report_id.c_str());
  return Status::Ok();
}

Status PrintKubernetesJobs(const ClusterPlan& p, const LaunchOptions& opt, bool dry_run) {
  if (!dry_run)
    return Status::Invalid(
        "--launcher k8s prints the manifests (--dry-run); apply them with kubectl apply -f -");
  ClusterPlan plan = p;
  plan.results = Absolute(plan.results);
  const std::vector<size_t> todo = Unfinished(plan, {});
  const std::string name = JobName(plan);
  // The image has the executables on PATH (deploy/Dockerfile): the pods call them by name.
  auto indent = [](const std::string& text, int n) {
    std::string out, pad(static_cast<size_t>(n), ' ');
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out += pad + line + "\n";
    return out;
  };
  std::ostringstream script;
  script << "set -eu\ncase \"$JOB_COMPLETION_INDEX\" in\n";
  for (size_t k = 0; k < todo.size(); ++k) {
    const TrainOptions& t = plan.trials[todo[k]];
    TrainOptions in_pod = t;
    in_pod.out = Absolute(t.out);
    script << "  " << k << ") out=" << ShellQuote(in_pod.out) << "; set -- "
           << ShellLine(TrainArgv(in_pod, "copo")) << " ;;  # " << t.label << "\n";
  }
  script << "  *) echo \"copo: no trial for index $JOB_COMPLETION_INDEX\" >&2; exit 2 ;;\n"
         << "esac\nmkdir -p \"$out\"\n[ -e \"$out/params.txtpb\" ] && set -- \"$@\" --resume\n"
         << "exec \"$@\"\n";
  const int cpus = CpusPerTrial(plan, todo);
  auto pod = [&](const std::string& container, const std::string& body, int cpu) {
    std::ostringstream s;
    s << "      restartPolicy: OnFailure\n"
      << "      securityContext: {runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001}\n"
      << "      containers:\n"
      << "        - name: " << container << "\n"
      << "          image: " << opt.image << "\n"
      << "          command: [\"/bin/sh\", \"-c\"]\n"
      << "          args:\n"
      << "            - |\n"
      << indent(body, 14) << "          resources:\n"
      << "            requests: {cpu: \"" << cpu << "\", memory: 2Gi}\n"
      << "          volumeMounts:\n"
      << "            - {name: results, mountPath: " << plan.results << "}\n"
      << "      volumes:\n"
      << "        - name: results\n"
      << "          persistentVolumeClaim: {claimName: " << opt.claim << "}\n";
    return s.str();
  };
  std::printf("# copo: %zu of %zu trials of %s to train; the results claim %s is mounted at %s\n",
              todo.size(), plan.trials.size(), plan.name.c_str(), opt.claim.c_str(),
              plan.results.c_str());
  std::printf("# generated by: %s\n", plan.command.c_str());
  if (!todo.empty()) {
    std::printf(
        "apiVersion: batch/v1\nkind: Job\nmetadata:\n  name: %s\n  labels: "
        "{app.kubernetes.io/name: "
        "copo, app.kubernetes.io/component: trials}\nspec:\n  completionMode: Indexed\n"
        "  completions: %zu\n  parallelism: %d\n"
        "  # A pod lost with its node comes back for its index and resumes the trial.\n"
        "  backoffLimit: %zu\n  template:\n    metadata:\n      labels: {app.kubernetes.io/name: "
        "copo, app.kubernetes.io/component: trials}\n    spec:\n%s---\n",
        name.c_str(), todo.size(),
        opt.max_concurrent > 0 ? std::min<int>(opt.max_concurrent, static_cast<int>(todo.size()))
                               : static_cast<int>(todo.size()),
        6 * todo.size(), pod("trial", script.str(), cpus).c_str());
  }
  // The report: until every trial is trained (copo ... --no-train exits 4 meanwhile).
  std::vector<std::string> report_argv = {"copo"};
  report_argv.insert(report_argv.end(), plan.report_args.begin(), plan.report_args.end());
  const std::string report_body = "while :; do\n  " + ShellLine(report_argv) +
                                  " && exit 0 || rc=$?\n  [ \"$rc\" = 4 ] || exit \"$rc\"\n"
                                  "  sleep 60\ndone\n";
  std::printf(
      "apiVersion: batch/v1\nkind: Job\nmetadata:\n  name: %s-report\n  labels: "
      "{app.kubernetes.io/name: copo, app.kubernetes.io/component: report}\nspec:\n"
      "  backoffLimit: 3\n  template:\n    metadata:\n      labels: {app.kubernetes.io/name: "
      "copo, app.kubernetes.io/component: report}\n    spec:\n%s",
      name.c_str(), pod("report", report_body, 1).c_str());
  return Status::Ok();
}

}  // namespace copo::coordinator
