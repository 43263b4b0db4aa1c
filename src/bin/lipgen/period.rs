//! Sample periods as people write them, for the sampled-data checks' reports.

/// Seconds as a person reads a sample period: `1 ms`, `285 µs`, `0.104 s`.
pub fn period(t: f64) -> String {
    if t >= 0.1 {
        format!("{} s", sig3(t))
    } else if t >= 1e-4 {
        format!("{} ms", sig3(t * 1e3))
    } else {
        format!("{} µs", sig3(t * 1e6))
    }
}

/// Three significant digits, without trailing zeros.
fn sig3(x: f64) -> String {
    let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periods_read_as_people_write_them() {
        assert_eq!(period(0.001), "1 ms");
        assert_eq!(period(0.000_284_7), "0.285 ms");
        assert_eq!(period(0.000_012_5), "12.5 µs");
        assert_eq!(period(0.104_43), "0.104 s");
        assert_eq!(period(0.002), "2 ms");
        assert_eq!(period(1.5), "1.5 s");
    }
}
