//! A switch for timing a change against the code it replaces, in one process (feature `ab`,
//! off by default).
//!
//! This project's machine drifts by tens of per cent over seconds, so two binaries timed one
//! after the other cannot show a change of a few per cent; one process that runs the old and
//! the new code on alternate frames can (bench/NOTES.md, "Profiling"). While trying a change,
//! keep both versions behind `if shadekit::ab::b() { new } else { old }` — read once per
//! frame, tile or batch, not in a per-pixel loop, where the load itself would cost — build
//! with `--features ab` and run `shadekit bench --ab`, which sets the switch before each frame
//! and reports the median ratio of consecutive frames. Without the feature [`b`] is the
//! constant `false` (the old code, and no cost), so a switch left behind changes nothing; a
//! change that lands keeps one version and drops its switch.

#[cfg(feature = "ab")]
static B: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether the library was built with the switch (the `ab` feature).
pub const ENABLED: bool = cfg!(feature = "ab");

/// Whether the code under test runs version B now: always `false` without the `ab` feature.
#[inline(always)]
pub fn b() -> bool {
    #[cfg(feature = "ab")]
    {
        B.load(std::sync::atomic::Ordering::Relaxed)
    }
    #[cfg(not(feature = "ab"))]
    {
        false
    }
}

/// Runs version B (`true`) or A from now on; does nothing without the `ab` feature (see
/// [`ENABLED`]).
pub fn set_b(on: bool) {
    #[cfg(feature = "ab")]
    B.store(on, std::sync::atomic::Ordering::Relaxed);
    #[cfg(not(feature = "ab"))]
    let _ = on;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_switch_is_b_only_when_built_with_it() {
        set_b(true);
        assert_eq!(b(), ENABLED);
        set_b(false);
        assert!(!b());
    }
}
