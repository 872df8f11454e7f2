//! `--shard K/N` and `--shard slurm`: which points a sweep run covers, from the flag or from a
//! Slurm job array's variables, every number checked (no wrap-around near 2^64), and the split
//! checked against the sweep's number of points before any work.

use solidpend::sweep::{Plan, Shard, rows};

use super::CliError;
use super::sweep::argument;

/// A `--shard` as given: which points, and what to name when its N does not fit the sweep.
pub(super) struct ShardArg {
    pub(super) shard: Shard,
    /// "--shard 3/8" or "$SLURM_ARRAY_TASK_COUNT = 8".
    pub(super) n_from: String,
}

/// One Slurm variable as a whole number; an unset or malformed one is refused by name.
fn slurm_var(name: &str) -> Result<Option<usize>, CliError> {
    let Ok(v) = std::env::var(name) else {
        return Ok(None);
    };
    v.trim().parse().map(Some).map_err(|_| {
        argument(format!(
            "--shard slurm: ${name} = {}: not a whole number",
            rows::clip(&v)
        ))
    })
}

/// K and N from a Slurm job array: task `id` of an array from `min` by `step`, `count` tasks.
/// Every step is checked (a task id near 2^64 must not wrap around to shard 0).
fn slurm_shard() -> Result<(usize, usize), CliError> {
    let need = |name: &str| -> Result<usize, CliError> {
        slurm_var(name)?.ok_or_else(|| {
            argument(format!(
                "--shard slurm: ${name} is not set; run inside a Slurm job array \
                 (sbatch --array=1-N), or give --shard K/N"
            ))
        })
    };
    let (id, min, count) = (
        need("SLURM_ARRAY_TASK_ID")?,
        need("SLURM_ARRAY_TASK_MIN")?,
        need("SLURM_ARRAY_TASK_COUNT")?,
    );
    let step = slurm_var("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1);
    if step == 0 {
        return Err(argument(
            "--shard slurm: $SLURM_ARRAY_TASK_STEP = 0: an array's step is at least 1".into(),
        ));
    }
    if count == 0 {
        return Err(argument(
            "--shard slurm: $SLURM_ARRAY_TASK_COUNT = 0: an array has at least one task".into(),
        ));
    }
    let off_array = || {
        argument(format!(
            "--shard slurm: $SLURM_ARRAY_TASK_ID = {id} is not a task of the array from \
             $SLURM_ARRAY_TASK_MIN = {min} by step {step} with $SLURM_ARRAY_TASK_COUNT = {count} \
             tasks"
        ))
    };
    let from_min = id.checked_sub(min).ok_or_else(off_array)?;
    if from_min % step != 0 {
        return Err(off_array());
    }
    let k = (from_min / step).checked_add(1).ok_or_else(off_array)?;
    if k > count {
        return Err(off_array());
    }
    Ok((k, count))
}

/// `--shard K/N` or `--shard slurm` (K and N from the Slurm job array's variables).
pub(super) fn shard(arg: Option<&str>) -> Result<ShardArg, CliError> {
    let Some(arg) = arg else {
        return Ok(ShardArg {
            shard: Shard::All,
            n_from: String::new(),
        });
    };
    let ((k, n), n_from) = if arg == "slurm" {
        let (k, n) = slurm_shard()?;
        ((k, n), format!("$SLURM_ARRAY_TASK_COUNT = {n}"))
    } else {
        let parsed = arg.split_once('/').and_then(|(k, n)| {
            Some((
                k.trim().parse::<usize>().ok()?,
                n.trim().parse::<usize>().ok()?,
            ))
        });
        let kn = parsed.ok_or_else(|| {
            argument(format!(
                "--shard {}: expected K/N with whole numbers (for example 2/8), or `slurm`",
                rows::clip(arg)
            ))
        })?;
        (kn, format!("--shard {}/{}", kn.0, kn.1))
    };
    if n == 0 || k == 0 || k > n {
        return Err(argument(format!(
            "--shard {arg}: shard {k} of {n} does not exist; K runs from 1 to N"
        )));
    }
    Ok(ShardArg {
        shard: Shard::Of { k, n },
        n_from,
    })
}

/// A shard's N against the sweep: more shards than points would leave shards empty, and a
/// merge would look for them all.
pub(super) fn check_split(plan: &Plan, n: usize, n_from: &str) -> Result<(), CliError> {
    let points = plan.sweep.len();
    if n > points {
        return Err(argument(format!(
            "{n_from}: the sweep {} has {points} points, so it splits into at most {points} \
             shards",
            plan.record.sweep_file
        )));
    }
    Ok(())
}
