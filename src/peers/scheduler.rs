//! Cluster schedulers as text: a Slurm job array of a batch's shards with its merge job and a
//! submit script, and the same shards as a Kubernetes Indexed Job. Pure: the caller writes the
//! files. Each task runs `x2c run --batch PLAN --shard I/N` (the index from the scheduler's own
//! variable: `SLURM_ARRAY_TASK_ID`, `JOB_COMPLETION_INDEX`), so the results are those of one
//! unsharded run, merged by `x2c merge`.

use std::fmt::Write;

/// What the scripts run and where.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayJob {
    /// The job's name (the plan's file stem).
    pub name: String,
    /// The x2c binary, absolute.
    pub x2c: String,
    /// The package directory, absolute, or `None` for the embedded aircraft.
    pub package: Option<String>,
    /// The plan, absolute.
    pub plan: String,
    /// The output directory, absolute.
    pub dir: String,
    /// Shards (array tasks), >= 1.
    pub shards: usize,
    /// CPUs per task.
    pub cpus_per_task: u32,
    /// Memory per task \[MiB\].
    pub mem_mib: u32,
    /// Wall-time limit per task, Slurm's `HH:MM:SS`.
    pub time: String,
    /// Slurm partition, if not the cluster's default.
    pub partition: Option<String>,
}

/// A POSIX shell word: single-quoted, with any single quote closed, escaped and reopened.
pub fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

impl ArrayJob {
    /// The x2c run of one shard, `index` a shell expression for its number.
    fn run_command(&self, index: &str) -> String {
        let mut c = format!("{} run", shell_quote(&self.x2c));
        if let Some(p) = &self.package {
            let _ = write!(c, " {}", shell_quote(p));
        }
        let _ = write!(
            c,
            " --batch {} --shard \"{index}/{}\" --out {}/shard-\"{index}\".csv",
            shell_quote(&self.plan),
            self.shards,
            shell_quote(&self.dir)
        );
        c
    }

    fn resources(&self, s: &mut String, what: &str) {
        let _ = writeln!(s, "#SBATCH --cpus-per-task={}", self.cpus_per_task);
        let _ = writeln!(s, "#SBATCH --mem={}M", self.mem_mib);
        let _ = writeln!(s, "#SBATCH --time={}", self.time);
        if let Some(p) = &self.partition {
            let _ = writeln!(s, "#SBATCH --partition={p}");
        }
        let _ = writeln!(s, "#SBATCH --output={}/logs/{what}.out", self.dir);
        let _ = writeln!(s, "#SBATCH --error={}/logs/{what}.err", self.dir);
    }

    /// `array.sh`: the job array, one task per shard.
    pub fn array_sh(&self) -> String {
        let mut s = String::from("#!/bin/bash\n");
        let _ = writeln!(
            s,
            "# Written by x2c slurm: the batch plan {} as a Slurm job array of {} shards.\n\
             # Task I flies the runs whose index k (from 0, in plan order) has k mod {} = I, and writes\n\
             # {}/shard-I.csv. A run's result depends on the plan and k only, so the shards\n\
             # merged (merge.sh) are the summary one unsharded run writes. A task killed and run again\n\
             # resumes from its shard-I.csv.partial. Submit with submit.sh; edit the resources to suit\n\
             # the cluster (memory in MiB; one x2c run needs a few MiB, a shard holds its summary rows).",
            self.plan, self.shards, self.shards, self.dir
        );
        let _ = writeln!(s, "#SBATCH --job-name={}", self.name);
        let _ = writeln!(s, "#SBATCH --array=0-{}", self.shards - 1);
        self.resources(&mut s, "shard-%a");
        s.push_str("set -euo pipefail\n");
        s.push_str("# x2c flies a shard's runs on as many threads as the task has CPUs\n");
        s.push_str("export RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
        let _ = writeln!(s, "exec {}", self.run_command("${SLURM_ARRAY_TASK_ID}"));
        s
    }

    /// `merge.sh`: the merge job, once every task has succeeded.
    pub fn merge_sh(&self) -> String {
        let mut s = String::from("#!/bin/bash\n");
        let _ = writeln!(
            s,
            "# Written by x2c slurm: joins the {} shards of {} into {}/summary.csv\n\
             # (and summary-stats.csv with a [dispersion]), exactly what one unsharded run writes.\n\
             # x2c merge refuses a missing, duplicated or foreign shard and names it.",
            self.shards, self.plan, self.dir
        );
        let _ = writeln!(s, "#SBATCH --job-name={}-merge", self.name);
        self.resources(&mut s, "merge");
        s.push_str("set -euo pipefail\n");
        let _ = writeln!(
            s,
            "exec {} merge {}/shard-{{0..{}}}.csv --out {}/summary.csv --force",
            shell_quote(&self.x2c),
            shell_quote(&self.dir),
            self.shards - 1,
            shell_quote(&self.dir)
        );
        s
    }

    /// `submit.sh`: submits the array, then the merge on its success (`afterok`); with
    /// `--wait` it returns when the merge has finished, with the merge's exit status.
    pub fn submit_sh(&self) -> String {
        let d = shell_quote(&self.dir);
        format!(
            "#!/bin/bash\n\
             # Written by x2c slurm: submits {d}/array.sh, then {d}/merge.sh to run once every\n\
             # task of the array has succeeded (a failed task cancels the merge).\n\
             #   ./submit.sh          returns once both are submitted\n\
             #   ./submit.sh --wait   returns when the merge has finished, with its exit status\n\
             set -euo pipefail\n\
             mkdir -p {d}/logs\n\
             array=$(sbatch --parsable {d}/array.sh)\n\
             array=${{array%%;*}}\n\
             echo \"array job $array: {n} tasks\"\n\
             if [ \"${{1:-}}\" = \"--wait\" ]; then\n\
             \x20 exec sbatch --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes --wait {d}/merge.sh\n\
             fi\n\
             sbatch --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes {d}/merge.sh\n",
            n = self.shards
        )
    }

    /// `job.yaml`: the shards as a Kubernetes Indexed Job (`completionMode: Indexed`, the shard
    /// from `JOB_COMPLETION_INDEX`), in `image`, with `dir` on the volume claim `claim`.
    pub fn kubernetes_yaml(&self, image: &str, claim: &str) -> String {
        let q = |s: &str| format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""));
        let cmd = self.run_command("${JOB_COMPLETION_INDEX}");
        format!(
            "# Written by x2c slurm --kubernetes: the batch plan {plan} as a Kubernetes Indexed Job of\n\
             # {n} shards. Pod I flies the runs whose index k has k mod {n} = I and writes\n\
             # {dir}/shard-I.csv; merge them with `x2c merge {dir}/shard-*.csv --out summary.csv`.\n\
             # The image must hold x2c at {x2c}, and the plan and the package at the paths below; the\n\
             # volume claim must hold {dir}, shared by the pods. kubectl apply -f job.yaml\n\
             apiVersion: batch/v1\n\
             kind: Job\n\
             metadata:\n\
             \x20 name: {name}\n\
             spec:\n\
             \x20 completionMode: Indexed\n\
             \x20 completions: {n}\n\
             \x20 parallelism: {n}\n\
             \x20 backoffLimit: {backoff}\n\
             \x20 template:\n\
             \x20   spec:\n\
             \x20     restartPolicy: Never\n\
             \x20     containers:\n\
             \x20       - name: x2c\n\
             \x20         image: {image}\n\
             \x20         command: [\"/bin/sh\", \"-c\"]\n\
             \x20         args:\n\
             \x20           - {cmd}\n\
             \x20         env:\n\
             \x20           - name: RAYON_NUM_THREADS\n\
             \x20             value: \"{cpus}\"\n\
             \x20         resources:\n\
             \x20           requests:\n\
             \x20             cpu: \"{cpus}\"\n\
             \x20             memory: {mem}Mi\n\
             \x20           limits:\n\
             \x20             cpu: \"{cpus}\"\n\
             \x20             memory: {mem}Mi\n\
             \x20         volumeMounts:\n\
             \x20           - name: work\n\
             \x20             mountPath: {dirq}\n\
             \x20     volumes:\n\
             \x20       - name: work\n\
             \x20         persistentVolumeClaim:\n\
             \x20           claimName: {claim}\n",
            plan = self.plan,
            n = self.shards,
            dir = self.dir,
            x2c = self.x2c,
            name = kube_name(&self.name),
            backoff = 2 * self.shards,
            image = q(image),
            cmd = q(&cmd),
            cpus = self.cpus_per_task,
            mem = self.mem_mib,
            dirq = q(&self.dir),
            claim = q(claim),
        )
    }
}

/// A Kubernetes object name: lower-case letters, digits and `-`, starting and ending with a letter
/// or digit, at most 63 characters.
pub fn kube_name(s: &str) -> String {
    let mut n: String = s.to_lowercase().chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '-' }).collect();
    n.truncate(63);
    let n = n.trim_matches('-').to_string();
    if n.is_empty() { "x2c-batch".into() } else { n }
}
