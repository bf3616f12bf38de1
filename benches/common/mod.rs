//! Machine-load helpers shared by the whole-process benchmarks: the machine
//! may be shared (builds, other benchmarks), so a run waits for idle
//! processors and a run during which other processes used the processor is
//! dropped and counted.

// Each benchmark uses a part of it.
#![allow(dead_code)]

use std::time::Instant;

/// Busy and total jiffies of all processors (Linux `/proc/stat`).
pub fn cpu_jiffies() -> Option<(u64, u64)> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    let v: Vec<u64> = stat
        .lines()
        .next()?
        .split_whitespace()
        .skip(1)
        .filter_map(|x| x.parse().ok())
        .collect();
    let total: u64 = v.iter().sum();
    // idle and iowait
    let idle = v.get(3)? + v.get(4).unwrap_or(&0);
    Some((total - idle, total))
}

/// User + system jiffies of this process's waited-for children.
pub fn children_jiffies() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = after.split_whitespace().collect();
    // Fields 16 and 17 of stat(5) (cutime, cstime); `after` starts at field 3.
    Some(fields.get(13)?.parse::<u64>().ok()? + fields.get(14)?.parse::<u64>().ok()?)
}

/// Waits (up to two minutes) until the processors have been idle for
/// 200 ms, so a run does not start beside someone else's build.
pub fn wait_for_idle() {
    wait_for_idle_up_to(std::time::Duration::from_secs(120));
}

/// [`wait_for_idle`] giving up after `limit`.
pub fn wait_for_idle_up_to(limit: std::time::Duration) {
    let deadline = Instant::now() + limit;
    while Instant::now() < deadline {
        let Some((b0, t0)) = cpu_jiffies() else {
            return;
        };
        std::thread::sleep(std::time::Duration::from_millis(200));
        let Some((b1, t1)) = cpu_jiffies() else {
            return;
        };
        if (b1 - b0) * 20 <= (t1 - t0).max(1) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_secs(1));
    }
}

/// User + system jiffies of this process and its waited-for children.
pub fn own_jiffies() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = after.split_whitespace().collect();
    // Fields 14 to 17 of stat(5) (utime, stime, cutime, cstime).
    (11..15).map(|i| fields.get(i)?.parse::<u64>().ok()).sum()
}

/// Processor time of all threads of this process so far, s (from
/// `/proc/self/task/*/schedstat`, nanoseconds, so a short run is measured
/// even on a busy machine).
pub fn process_cpu_s() -> Option<f64> {
    let mut ns: u64 = 0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        ns += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

/// The processor time of everyone but this process (and its children)
/// from [`Window::open`] to [`Window::others`].
pub struct Window {
    start: Option<((u64, u64), u64)>,
}

impl Window {
    pub fn open() -> Self {
        Self {
            start: cpu_jiffies().zip(own_jiffies()),
        }
    }

    /// Jiffies other processes were busy since `open`, when readable.
    pub fn others(&self) -> Option<u64> {
        let ((b0, _), o0) = self.start?;
        let ((b1, _), o1) = cpu_jiffies().zip(own_jiffies())?;
        Some((b1 - b0).saturating_sub(o1 - o0))
    }
}
