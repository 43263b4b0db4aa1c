//! The progress of a long `simulate` on standard error, never on standard output (which holds
//! the summary): on a terminal, one line redrawn in place about every second once a run has
//! taken a second (cleared at the end); with `--progress always`, also when standard error is
//! not a terminal, one line at each tenth of the samples, for logs.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

use lac_verify::simulate::{Progress, number};

/// When `simulate` shows its progress (`--progress`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum When {
    /// On a terminal, for runs longer than a second.
    Auto,
    /// Always: a line at each tenth of the samples (one line redrawn on a terminal).
    Always,
    /// Never.
    Never,
}

/// The clock is read once per this many samples (and at each tenth), not at every sample.
const CLOCK_EVERY: usize = 1024;

/// Shows a run's progress as [`When`] says, on `W` (standard error).
pub struct Meter<W: Write = std::io::Stderr> {
    out: W,
    on: bool,
    /// Redraw one line in place (a terminal) instead of writing a line each time.
    redraw: bool,
    /// Nothing is shown before the run has taken this long.
    delay: Duration,
    t_end: f64,
    start: Instant,
    last: Option<Instant>,
    /// The next tenth of the samples to report (1 = 10%).
    next_tenth: usize,
}

impl Meter {
    /// A meter on standard error for a run of `t_end` simulated seconds, starting now.
    pub fn new(when: When, t_end: f64) -> Self {
        let err = std::io::stderr();
        let terminal = err.is_terminal();
        Meter::on(err, when, terminal, t_end, Instant::now())
    }

    /// Takes the progress after a sample; shows it when due.
    pub fn update(&mut self, p: Progress) {
        self.update_at(p, Instant::now);
    }
}

impl<W: Write> Meter<W> {
    /// A meter writing to `out`, a terminal or not, for a run of `t_end` s started at `start`.
    fn on(out: W, when: When, terminal: bool, t_end: f64, start: Instant) -> Self {
        Meter {
            out,
            on: match when {
                When::Auto => terminal,
                When::Always => true,
                When::Never => false,
            },
            redraw: terminal,
            delay: if when == When::Always {
                Duration::ZERO
            } else {
                Duration::from_secs(1)
            },
            t_end,
            start,
            last: None,
            next_tenth: 1,
        }
    }

    /// [`Meter::update`] with the clock `now`, read only when a line may be due.
    fn update_at(&mut self, p: Progress, now: impl FnOnce() -> Instant) {
        if !self.on {
            return;
        }
        let tenth = (p.done * 10 / p.steps.max(1)).min(10);
        let crossed = tenth >= self.next_tenth;
        if crossed {
            self.next_tenth = tenth + 1;
        }
        if !crossed && (!self.redraw || !p.done.is_multiple_of(CLOCK_EVERY)) {
            return;
        }
        let now = now();
        let elapsed = now - self.start;
        if elapsed < self.delay {
            return;
        }
        let second_since_last = self.last.is_none_or(|l| now - l >= Duration::from_secs(1));
        if !crossed && !second_since_last {
            return;
        }
        self.last = Some(now);
        let line = format!(
            "    simulating: t = {} s of {} s ({}%), {} of {} samples, {:.1} s",
            crate::sim_args::fixed(p.t),
            number(self.t_end),
            p.done * 100 / p.steps.max(1),
            p.done,
            p.steps,
            elapsed.as_secs_f64()
        );
        let _ = if self.redraw {
            write!(self.out, "\r\x1b[2K{line}")
        } else {
            writeln!(self.out, "{line}")
        };
        let _ = self.out.flush();
    }

    /// The run is over: clears a redrawn line.
    pub fn finish(&mut self) {
        if self.redraw && self.last.is_some() {
            let _ = write!(self.out, "\r\x1b[2K");
            let _ = self.out.flush();
        }
    }
}

/// Progress of a long job made of steps (the sampled-data check's scenarios and probes) on
/// standard error: nothing for the first second unless `always`; then on a terminal one line
/// redrawn in place and cleared at the end, into a pipe or a log a line per step.
pub struct Ticker<W: Write = std::io::Stderr> {
    out: W,
    on: bool,
    redraw: bool,
    delay: Duration,
    start: Instant,
    drawn: bool,
}

impl Ticker {
    /// A ticker for `when` on standard error, its clock started now.
    pub fn new(when: When) -> Self {
        let err = std::io::stderr();
        let terminal = err.is_terminal();
        Ticker::on(err, when, terminal, Instant::now())
    }

    /// Shows `what` with the time since the start, once past the delay.
    pub fn show(&mut self, what: &str) {
        self.show_at(what, Instant::now());
    }
}

impl<W: Write> Ticker<W> {
    fn on(out: W, when: When, terminal: bool, start: Instant) -> Self {
        Ticker {
            out,
            on: match when {
                When::Auto => terminal,
                When::Always => true,
                When::Never => false,
            },
            redraw: terminal,
            delay: if when == When::Always {
                Duration::ZERO
            } else {
                Duration::from_secs(1)
            },
            start,
            drawn: false,
        }
    }

    fn show_at(&mut self, what: &str, now: Instant) {
        let elapsed = now - self.start;
        if !self.on || elapsed < self.delay {
            return;
        }
        let line = format!("  {what} ({:.1} s)", elapsed.as_secs_f64());
        let _ = if self.redraw {
            write!(self.out, "\r\x1b[2K{line}")
        } else {
            writeln!(self.out, "{line}")
        };
        let _ = self.out.flush();
        self.drawn = true;
    }

    /// Clears a redrawn line, if one was drawn.
    pub fn finish(&mut self) {
        if self.redraw && self.drawn {
            let _ = write!(self.out, "\r\x1b[2K");
            let _ = self.out.flush();
            self.drawn = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs a meter over `steps` samples of 1 ms, the clock advancing `per_sample` per sample;
    /// what it wrote.
    fn shown(when: When, terminal: bool, steps: usize, per_sample: Duration) -> String {
        let start = Instant::now();
        let mut m = Meter::on(Vec::new(), when, terminal, steps as f64 * 1e-3, start);
        for done in 1..=steps {
            let p = Progress {
                done,
                steps,
                t: done as f64 * 1e-3,
            };
            m.update_at(p, || start + per_sample * done as u32);
        }
        m.finish();
        String::from_utf8(m.out).unwrap()
    }

    const CLEAR: &str = "\r\x1b[2K";

    #[test]
    fn a_terminal_sees_one_line_redrawn_once_a_run_takes_a_second_then_cleared() {
        // 100 000 samples at 50 µs each: 5 s.
        let out = shown(When::Auto, true, 100_000, Duration::from_micros(50));
        let draws: Vec<&str> = out.split(CLEAR).filter(|d| !d.is_empty()).collect();
        assert!(out.ends_with(CLEAR) && !out.contains('\n'), "{out:?}");
        // Nothing before the first second (20 000 samples); from there each tenth, and between
        // tenths a redraw once a second has passed (the clock read every 1024 samples).
        let shown: Vec<(&str, &str)> = draws
            .iter()
            .map(|d| {
                let pct = d.split(['(', ')']).nth(1).unwrap();
                (pct, d.rsplit(", ").next().unwrap())
            })
            .collect();
        assert_eq!(
            shown,
            [
                ("20%", "1.0 s"),
                ("30%", "1.5 s"),
                ("40%", "2.0 s"),
                ("50%", "2.5 s"),
                ("60%", "3.0 s"),
                ("70%", "3.5 s"),
                ("80%", "4.0 s"),
                ("90%", "4.5 s"),
                ("100%", "5.0 s"),
            ],
            "{draws:?}"
        );
    }

    #[test]
    fn a_slow_run_on_a_terminal_is_redrawn_about_every_second() {
        // 100 000 samples at 200 µs each: 20 s, a tenth every 2 s.
        let out = shown(When::Auto, true, 100_000, Duration::from_micros(200));
        let elapsed: Vec<&str> = out
            .split(CLEAR)
            .filter(|d| !d.is_empty())
            .map(|d| d.rsplit(", ").next().unwrap())
            .collect();
        assert_eq!(
            elapsed,
            [
                "1.0 s", "2.0 s", "3.1 s", "4.0 s", "5.1 s", "6.0 s", "7.2 s", "8.0 s", "9.0 s",
                "10.0 s", "11.1 s", "12.0 s", "13.1 s", "14.0 s", "15.2 s", "16.0 s", "17.2 s",
                "18.0 s", "19.0 s", "20.0 s"
            ],
            "{out:?}"
        );
    }

    #[test]
    fn a_short_run_on_a_terminal_shows_nothing() {
        // 10 000 samples in 0.5 s.
        assert_eq!(
            shown(When::Auto, true, 10_000, Duration::from_micros(50)),
            ""
        );
    }

    #[test]
    fn a_pipe_sees_nothing_unless_asked_then_a_line_per_tenth() {
        assert_eq!(
            shown(When::Auto, false, 100_000, Duration::from_micros(50)),
            ""
        );
        assert_eq!(
            shown(When::Never, true, 100_000, Duration::from_micros(50)),
            ""
        );
        let out = shown(When::Always, false, 100, Duration::from_millis(1));
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines.len(), 10, "{out}");
        assert_eq!(
            lines[0],
            "    simulating: t = 0.0100 s of 0.1 s (10%), 10 of 100 samples, 0.0 s"
        );
        assert_eq!(
            lines[9],
            "    simulating: t = 0.1000 s of 0.1 s (100%), 100 of 100 samples, 0.1 s"
        );
    }

    #[test]
    fn a_ticker_is_silent_for_a_second_then_shows_each_step() {
        let start = Instant::now();
        let mut t = Ticker::on(Vec::new(), When::Auto, false, start);
        t.on = true; // as `auto` on a terminal, but written line by line
        t.show_at("first", start + Duration::from_millis(400));
        t.show_at("second", start + Duration::from_millis(1500));
        t.finish();
        assert_eq!(String::from_utf8(t.out).unwrap(), "  second (1.5 s)\n");
        let mut t = Ticker::on(Vec::new(), When::Always, true, start);
        t.show_at("probe", start + Duration::from_millis(100));
        t.finish();
        assert_eq!(
            String::from_utf8(t.out).unwrap(),
            format!("{CLEAR}  probe (0.1 s){CLEAR}")
        );
        let mut t = Ticker::on(Vec::new(), When::Never, true, start);
        t.show_at("probe", start + Duration::from_secs(5));
        assert!(t.out.is_empty());
    }
}
