//! Memory limits: the machine's default limit, sizes as people write them (`2G`, `500M`), and
//! vectors allocated fallibly, so a problem too large for the machine is an error that says so
//! instead of an abort.
//!
//! The readers and transcriptions above this crate estimate what they will need from the
//! declared sizes before allocating and refuse above a limit; [`default_max_memory`] is the
//! one default of those limits.

use thiserror::Error;

/// The limit when the machine's memory is unknown: 4 GiB.
const FALLBACK_LIMIT: u64 = 4 << 30;

/// The default memory limit: half the machine's memory (`MemTotal` of `/proc/meminfo` on
/// Linux), else 4 GiB. Read once per process.
pub fn default_max_memory() -> u64 {
    static LIMIT: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *LIMIT.get_or_init(|| machine_memory().map_or(FALLBACK_LIMIT, |m| m / 2))
}

/// `MemTotal` of `/proc/meminfo`, in bytes.
fn machine_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

/// Bytes as `1.5 GiB`, `20.0 MiB`, `512 B`.
pub fn human_bytes(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = bytes as f64;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{bytes} B")
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

/// Parses a size: a number of bytes with an optional suffix `K`, `M`, `G`, `T` (powers of
/// 1024; `KB`, `KiB`, ... too), e.g. `2G`, `500M`, `1.5G`, `1048576`. `None` for anything
/// else, and for sizes below one byte.
pub fn parse_bytes(s: &str) -> Option<u64> {
    let t = s.trim();
    let split = t.find(|c: char| c.is_ascii_alphabetic()).unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let factor: f64 = match unit.to_ascii_uppercase().as_str() {
        "" | "B" => 1.0,
        "K" | "KB" | "KIB" => 1024.0,
        "M" | "MB" | "MIB" => 1024.0 * 1024.0,
        "G" | "GB" | "GIB" => 1024.0 * 1024.0 * 1024.0,
        "T" | "TB" | "TIB" => 1024.0 * 1024.0 * 1024.0 * 1024.0,
        _ => return None,
    };
    let bytes = number.trim().parse::<f64>().ok()? * factor;
    (bytes.is_finite() && bytes >= 1.0 && bytes < u64::MAX as f64).then_some(bytes as u64)
}

/// A buffer the allocator could not provide.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error(
    "out of memory: {what} needs {}; free memory or solve a smaller problem",
    human_bytes(*bytes)
)]
pub struct AllocError {
    /// The buffer.
    pub what: &'static str,
    /// Its size in bytes.
    pub bytes: u64,
}

/// An empty vector with room for `n` elements, or an [`AllocError`] naming `what` when the
/// memory is not there.
pub fn try_with_capacity<T>(n: usize, what: &'static str) -> Result<Vec<T>, AllocError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| AllocError {
        what,
        bytes: (n as u64).saturating_mul(std::mem::size_of::<T>() as u64),
    })?;
    Ok(v)
}

/// `n` copies of `value`, or an [`AllocError`] naming `what` when the memory is not there.
pub fn try_filled<T: Clone>(n: usize, value: T, what: &'static str) -> Result<Vec<T>, AllocError> {
    let mut v = try_with_capacity(n, what)?;
    v.resize(n, value);
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_their_suffixes() {
        assert_eq!(parse_bytes("2G"), Some(2 << 30));
        assert_eq!(parse_bytes("500M"), Some(500 << 20));
        assert_eq!(parse_bytes("1.5k"), Some(1536));
        assert_eq!(parse_bytes("4096"), Some(4096));
        for bad in ["lots", "-1G", "2X", "0", "inf", ""] {
            assert_eq!(parse_bytes(bad), None, "{bad}");
        }
    }

    #[test]
    fn the_default_limit_is_some_memory() {
        assert!(default_max_memory() >= 1 << 20);
    }

    #[test]
    fn an_impossible_buffer_is_an_error_naming_it() {
        let e = try_filled(usize::MAX / 8, 0.0f64, "the bounds").unwrap_err();
        assert_eq!(e.what, "the bounds");
        assert!(e.to_string().contains("out of memory: the bounds"), "{e}");
        assert_eq!(try_filled(3, 1.5, "x").unwrap(), vec![1.5; 3]);
    }
}
