//! Per-stage timers of [`Simulation::step`](crate::Simulation::step), read off a clock the
//! caller supplies (this crate has no clocks: it builds for `wasm32-unknown-unknown`, where
//! `std::time` panics). A leaf: it uses nothing of the model.
//!
//! With no clock set (the default) the step only tests that the clock is absent at each
//! stage's end, a branch the processor predicts; with one set, each stage's end reads the
//! clock once and adds the time since the previous reading to the stage that just ran.

/// A clock: seconds since any fixed origin, never decreasing (e.g. a static `Instant`'s
/// `elapsed()`, or `performance.now() / 1e3` in a browser).
pub type Clock = fn() -> f64;

/// The parts of a step the timers tell apart, in the order the step runs them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Take-off and flight (`toss/`).
    Toss,
    /// The previous heights kept, the pose's force (`motion/`), the flow force low-passed and
    /// the sleep test.
    Motion,
    /// The group's moments (2.1, 2.2).
    Moments,
    /// The deformation surface and the sliding (2.3–2.15).
    Surface,
    /// The volume correction (2.16, 2.17) and the fields' carry with the group.
    VolumeCorrection,
    /// Boundaries A, B and K (3.4–3.9) and the drain towards the rim.
    SpillBoundary,
    /// The tool's entry and, later in the step, its push, scoop and spill (`tools/`).
    Tool,
    /// The push's pile limit and the repose collapse (`flow/`).
    Collapse,
    /// Whether the wall holds the group, and the push undone where it does.
    Wall,
    /// The spill (3.10–3.12), or the lattice-only model's gathering of thin layers.
    Spill,
    /// Free-fall particles: emission, flight, landing (3.4.3).
    FreeFall,
    /// The plate's and the counter's settling.
    Landed,
    /// Heat, with heat on (`heat/`).
    Heat,
    /// The drawing: existence probability (3.1–3.3) on the pan, the plate and the counter.
    Draw,
    /// The test whether the pan falls asleep.
    Sleep,
}

impl Stage {
    /// Every stage, in the order the step runs them.
    pub const ALL: [Stage; 15] = [
        Stage::Toss,
        Stage::Motion,
        Stage::Moments,
        Stage::Surface,
        Stage::VolumeCorrection,
        Stage::SpillBoundary,
        Stage::Tool,
        Stage::Collapse,
        Stage::Wall,
        Stage::Spill,
        Stage::FreeFall,
        Stage::Landed,
        Stage::Heat,
        Stage::Draw,
        Stage::Sleep,
    ];

    /// The stage's name in reports (`volume_correction`).
    pub fn name(self) -> &'static str {
        match self {
            Stage::Toss => "toss",
            Stage::Motion => "motion",
            Stage::Moments => "moments",
            Stage::Surface => "deformation_surface",
            Stage::VolumeCorrection => "volume_correction",
            Stage::SpillBoundary => "spill_boundary",
            Stage::Tool => "tool",
            Stage::Collapse => "repose_collapse",
            Stage::Wall => "wall",
            Stage::Spill => "spill",
            Stage::FreeFall => "free_fall",
            Stage::Landed => "landed_heaps",
            Stage::Heat => "heat",
            Stage::Draw => "existence_probability",
            Stage::Sleep => "sleep",
        }
    }
}

/// The time each stage took over the steps since the clock was set, s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    seconds: [f64; Stage::ALL.len()],
    /// Steps timed (refused steps are not).
    steps: u64,
}

impl StageTimes {
    /// Time spent in `stage`, s, over all the steps timed.
    pub fn seconds(&self, stage: Stage) -> f64 {
        self.seconds[stage as usize]
    }
    /// Steps timed.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Time spent in all the stages, s.
    pub fn total_s(&self) -> f64 {
        self.seconds.iter().sum()
    }
    /// Each stage with its time, s, in the order the step runs them.
    pub fn iter(&self) -> impl Iterator<Item = (Stage, f64)> + '_ {
        Stage::ALL.iter().map(|&s| (s, self.seconds(s)))
    }
}

/// A clock and the times read off it (held by the simulation while timing is on).
#[derive(Clone, Copy, Debug)]
pub(crate) struct StageTimer {
    clock: Clock,
    /// The clock's reading at the end of the last stage timed, s.
    last_s: f64,
    pub(crate) times: StageTimes,
}

impl StageTimer {
    pub(crate) fn new(clock: Clock) -> StageTimer {
        StageTimer {
            clock,
            last_s: 0.0,
            times: StageTimes::default(),
        }
    }

    /// A step begins: the next stage is timed from now.
    #[inline]
    pub(crate) fn start(&mut self) {
        self.last_s = (self.clock)();
        self.times.steps += 1;
    }

    /// `stage` has just ended: the time since the last reading is its.
    #[inline]
    pub(crate) fn lap(&mut self, stage: Stage) {
        let now = (self.clock)();
        self.times.seconds[stage as usize] += now - self.last_s;
        self.last_s = now;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::sync::atomic::{AtomicU64, Ordering};

    /// A clock that advances 1 s at every reading.
    fn ticking() -> f64 {
        static T: AtomicU64 = AtomicU64::new(0);
        T.fetch_add(1, Ordering::Relaxed) as f64
    }

    #[test]
    fn each_lap_goes_to_the_stage_that_just_ended() {
        let mut t = StageTimer::new(ticking);
        t.start();
        t.lap(Stage::Toss);
        t.lap(Stage::Draw);
        t.lap(Stage::Draw);
        t.start();
        t.lap(Stage::Spill);
        assert_eq!(t.times.steps(), 2);
        assert_eq!(t.times.seconds(Stage::Toss), 1.0);
        assert_eq!(t.times.seconds(Stage::Draw), 2.0);
        assert_eq!(t.times.seconds(Stage::Spill), 1.0);
        assert_eq!(t.times.total_s(), 4.0);
        assert_eq!(t.times.iter().count(), Stage::ALL.len());
    }

    #[test]
    fn stages_are_listed_once_each_in_order_with_distinct_names() {
        for (k, s) in Stage::ALL.iter().enumerate() {
            assert_eq!(*s as usize, k);
            assert!(Stage::ALL[..k].iter().all(|o| o.name() != s.name()));
        }
    }
}
