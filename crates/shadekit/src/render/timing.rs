//! How long each stage of a frame took: where a frame's time goes, and which stages gain from
//! more threads (`shadekit bench` reports them; bench/NOTES.md reads a run's table). Measured
//! only where [`RenderOptions::time_stages`](super::RenderOptions::time_stages) asks: the clock
//! (`std::time::Instant`) is not on every target the library builds for.

use std::time::{Duration, Instant};

/// The wall-clock time of each stage of a frame, on the thread that drives it. The stages run
/// one after another, each on every thread; `total` is the whole frame, the stages and what
/// lies between them (sizing the frame's buffers, handing out the bands, recycling).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Every draw's vertices transformed and projected.
    pub vertex: Duration,
    /// Triangles clipped, culled and set up in fixed point.
    pub setup: Duration,
    /// Gouraud draws' vertices lit (zero without such draws).
    pub vertex_lighting: Duration,
    /// Raster triangles sorted into the tiles' lists.
    pub binning: Duration,
    /// The tiles: background, depth test, shading and resolve into the image.
    pub tiles: Duration,
    pub total: Duration,
}

/// Laps of a frame: each [`Stopwatch::lap`] is the time since the one before (since the start
/// for the first); all zero, and no clock read, when not measuring.
pub(crate) struct Stopwatch {
    /// The start and the last lap, when measuring.
    marks: Option<(Instant, Instant)>,
}

impl Stopwatch {
    pub fn start(measure: bool) -> Stopwatch {
        Stopwatch { marks: measure.then(|| (Instant::now(), Instant::now())) }
    }

    /// The time since the last lap.
    pub fn lap(&mut self) -> Duration {
        match &mut self.marks {
            Some((_, last)) => {
                let now = Instant::now();
                let lap = now - *last;
                *last = now;
                lap
            }
            None => Duration::ZERO,
        }
    }

    /// The time since the start.
    pub fn total(&self) -> Duration {
        self.marks.map_or(Duration::ZERO, |(start, _)| start.elapsed())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laps_add_up_to_at_most_the_total_and_are_zero_when_not_measuring() {
        let mut on = Stopwatch::start(true);
        let spin = || {
            let t = Instant::now();
            while t.elapsed() < Duration::from_micros(200) {}
        };
        spin();
        let first = on.lap();
        spin();
        let second = on.lap();
        assert!(first >= Duration::from_micros(200) && second >= Duration::from_micros(200));
        assert!(first + second <= on.total());

        let mut off = Stopwatch::start(false);
        spin();
        assert_eq!((off.lap(), off.total()), (Duration::ZERO, Duration::ZERO));
    }
}
