//! The step's per-stage timers (`base/timers.rs`): the caller sets a clock, the step reads it
//! at the end of each stage, the caller reads the times back.

use super::Simulation;
use crate::base::timers::{Clock, Stage, StageTimer, StageTimes};

impl Simulation {
    /// Times every stage of each following step off `clock` (from zero), or, with `None`,
    /// stops timing. Timing reads the clock and changes no bit of the simulation.
    pub fn set_stage_clock(&mut self, clock: Option<Clock>) {
        self.timer = clock.map(StageTimer::new);
    }

    /// The time each stage took over the steps since the clock was set; `None` without one.
    pub fn stage_times(&self) -> Option<&StageTimes> {
        self.timer.as_ref().map(|t| &t.times)
    }

    /// A step begins: times the next stage from now (timing on).
    #[inline(always)]
    pub(super) fn start_timing(&mut self) {
        if let Some(t) = &mut self.timer {
            t.start();
        }
    }

    /// `stage` has just ended (timing on).
    #[inline(always)]
    pub(super) fn lap(&mut self, stage: Stage) {
        if let Some(t) = &mut self.timer {
            t.lap(stage);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{recording, replay, SimConfig, Simulation, Stage};
    use core::sync::atomic::{AtomicU64, Ordering};

    /// A clock that advances 1 s at every reading.
    fn ticking() -> f64 {
        static T: AtomicU64 = AtomicU64::new(0);
        T.fetch_add(1, Ordering::Relaxed) as f64
    }

    #[test]
    fn timing_changes_no_bit_and_times_every_step() {
        let text = include_str!("../../../../recordings/chef-toss.jsonl");
        let rec = recording::parse(text).expect("shipped recording parses");
        let mut plain = Simulation::new(SimConfig::default()).expect("default config");
        let mut timed = plain.clone();
        timed.set_stage_clock(Some(ticking));
        let steps = replay::replay(&mut plain, &rec, 120.0, |_, _| {}).expect("replays");
        replay::replay(&mut timed, &rec, 120.0, |_, _| {}).expect("replays");
        let bits = |s: &Simulation| -> Vec<u64> {
            let heaps = [s.pan(), s.plate(), s.counter()];
            heaps
                .iter()
                .flat_map(|h| h.height_m.iter().map(|x| x.to_bits()))
                .collect()
        };
        assert_eq!(bits(&plain), bits(&timed));
        assert_eq!(plain.volumes(), timed.volumes());
        assert_eq!(plain.stats(), timed.stats());
        assert!(plain.stage_times().is_none());
        let times = timed.stage_times().expect("clock set");
        assert_eq!(times.steps(), steps);
        // Every step ends its toss and its drawing, asleep or not.
        assert!(times.seconds(Stage::Toss) >= steps as f64);
        assert!(times.seconds(Stage::Draw) >= steps as f64);
        timed.set_stage_clock(None);
        assert!(timed.stage_times().is_none());
    }
}
