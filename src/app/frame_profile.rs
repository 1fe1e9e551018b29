//! With `CAUSTIC_PROFILE_UI` set, the window reports its frame times to stderr every 50
//! frames: the UI's own work per frame (building and laying out every widget, the image
//! texture) and the interval between frame starts (which adds eframe's painting and the wait
//! for the next repaint), with the render passes seen meanwhile.

use std::time::Instant;

pub struct FrameProfile {
    started: Instant,
    last_frame: Option<Instant>,
    work_ms: Vec<f64>,
    interval_ms: Vec<f64>,
    passes: Vec<String>,
}

impl FrameProfile {
    const WINDOW: usize = 50;

    /// A profile if `CAUSTIC_PROFILE_UI` is set.
    pub fn from_env() -> Option<FrameProfile> {
        std::env::var_os("CAUSTIC_PROFILE_UI").map(|_| FrameProfile {
            started: Instant::now(),
            last_frame: None,
            work_ms: Vec::new(),
            interval_ms: Vec::new(),
            passes: Vec::new(),
        })
    }

    /// Records a frame that began at `start` and took `work` of the UI's time while the
    /// render was in `pass`; every 50 frames, the report line.
    pub fn record(&mut self, start: Instant, pass: String) -> Option<String> {
        self.work_ms.push(start.elapsed().as_secs_f64() * 1e3);
        if let Some(last) = self.last_frame.replace(start) {
            self.interval_ms.push((start - last).as_secs_f64() * 1e3);
        }
        let kind = pass.split('(').next().unwrap_or("").to_string();
        if !self.passes.contains(&kind) {
            self.passes.push(kind);
        }
        if self.work_ms.len() < Self::WINDOW {
            return None;
        }
        let (work, interval) =
            (median_worst(&mut self.work_ms), median_worst(&mut self.interval_ms));
        let line = format!(
            "ui frames to {:.1} s ({}): work median {:.2} ms, worst {:.2} ms; interval median {:.1} ms, worst {:.1} ms",
            self.started.elapsed().as_secs_f64(),
            self.passes.join(", "),
            work.0,
            work.1,
            interval.0,
            interval.1
        );
        self.work_ms.clear();
        self.interval_ms.clear();
        self.passes.clear();
        Some(line)
    }
}

/// The median and the largest of `v` (0 when empty).
fn median_worst(v: &mut [f64]) -> (f64, f64) {
    if v.is_empty() {
        return (0.0, 0.0);
    }
    v.sort_by(|a, b| a.total_cmp(b));
    (v[v.len() / 2], v[v.len() - 1])
}
