#include "fluidbed/tools/sweep_cluster.hpp"

#include <algorithm>
#include <sstream>

#include "fluidbed/io/atomic_file.hpp"
#include "fluidbed/io/subprocess.hpp"
#include "fluidbed/run/config_reader.hpp"

namespace fluidbed {

namespace fs = std::filesystem;

std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string("_-./=:,+@%").find(c) != std::string::npos;
  });
  if (plain) return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

namespace {

// Shortest text that reads back as the same double (JSON's), so the task's run gets the same end.
std::string number_word(double v) { return nlohmann::json(v).dump(); }

// sbatch reads its directives up to the first blank and knows no quoting; '%' starts a pattern.
std::string sbatch_path(const fs::path& p) {
  const std::string s = p.string();
  if (s.find_first_of(" \t\n\r\"'\\%") != std::string::npos) {
    throw ConfigError("sweep: --slurm: the output folder " + s +
                      " holds a blank, quote, backslash or %, which an #SBATCH line cannot carry; expected a plain path");
  }
  return s;
}

// Each run's command is one line of commands.txt.
fs::path one_line(const fs::path& p, const std::string& what) {
  if (p.string().find_first_of("\n\r") != std::string::npos) {
    throw ConfigError("sweep: --slurm: " + what + " " + p.string() + " holds a line break; expected a path on one line");
  }
  return p;
}

}  // namespace

ClusterSweep write_cluster_sweep(SweepSpec spec, const SweepOptions& o, const SlurmOptions& slurm) {
  spec = with_options(std::move(spec), o);
  const std::vector<nlohmann::json> configs = checked_run_configs(spec);
  const fs::path here = one_line(fs::current_path(), "the current folder");
  const fs::path out = (here / spec.output_dir).lexically_normal();
  const fs::path sweep_file = one_line(fs::absolute(spec.file).lexically_normal(), "the sweep file");
  const fs::path exe = one_line(slurm.fluidbed.empty() ? current_executable() : slurm.fluidbed, "the fluidbed binary");
  const std::string log_file = sbatch_path(out) + "/slurm-%A_%a.out";  // checked before anything is written

  // Only the option: a task reads the sweep file's own end_time itself.
  std::string end_option;
  if (o.end_time_s) end_option = " --end " + number_word(*o.end_time_s);
  ClusterSweep job;
  job.gather = shell_word(exe.string()) + " sweep " + shell_word(sweep_file.string()) + end_option;
  if (o.from_s) job.gather += " --from " + number_word(*o.from_s);
  if (o.to_s) job.gather += " --to " + number_word(*o.to_s);
  if (!o.plots) job.gather += " --no-plots";

  // A task starts in the folder the sweep was written from, where the sweep's relative paths hold.
  std::ostringstream commands;
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    const fs::path folder = run_folder(spec, spec.runs[i]);
    fs::create_directories(folder);
    write_sweep_input(folder, configs[i]);
    commands << "cd " << shell_word(here.string()) << " && exec " << shell_word(exe.string()) << " sweep "
             << shell_word(sweep_file.string()) << " --run " << shell_word(spec.runs[i].name) << end_option << "\n";
  }
  job.runs = spec.runs.size();
  job.commands = out / "commands.txt";
  job.sbatch = out / "sweep.sbatch";
  write_text_file_atomically(job.commands, commands.str());

  std::string name = sweep_file.stem().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  }
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# " << sweep_file.string() << " as a SLURM job array, written by fluidbed sweep --slurm\n"
    << "# (docs/analysis.md, \"Running a sweep on a cluster\"). Task k runs line k + 1 of commands.txt:\n"
    << "# run k of the sweep, kept when it finished earlier, resumed from its checkpoint when it\n"
    << "# stopped, else started. Submit it again after a time-out. Afterwards, in " << here.string() << ",\n"
    << "#   " << job.gather << "\n"
    << "# analyses the runs together (and resumes any that did not finish).\n";
  s << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --array=0-" << spec.runs.size() - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << slurm.cpus_per_task << "\n";
  if (!slurm.partition.empty()) s << "#SBATCH --partition=" << slurm.partition << "\n";
  if (!slurm.account.empty()) s << "#SBATCH --account=" << slurm.account << "\n";
  if (!slurm.time.empty()) s << "#SBATCH --time=" << slurm.time << "\n";
  if (!slurm.memory.empty()) s << "#SBATCH --mem=" << slurm.memory << "\n";
  // B: signals the batch shell, which the line's exec has made the run itself; a plain TERM@120
  // signals only job steps (srun), and these tasks have none.
  s << "#SBATCH --signal=B:TERM@" << kSlurmSignalMarginS << "\n"
    << "#SBATCH --output=" << log_file << "\n"
    << "set -eu\n"
    << "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << shell_word(job.commands.string()) << ")\n"
    << "eval \"$line --threads $SLURM_CPUS_PER_TASK\"\n";
  write_text_file_atomically(job.sbatch, s.str());
  return job;
}

}  // namespace fluidbed
