//! A small CSV writer for results: a header of named columns, then rows of
//! numbers. Rows are flushed as they are written, so a run that stops early
//! keeps everything written up to then.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::IoError;

/// Writes rows of `f64` under a fixed header.
pub struct CsvWriter {
    path: PathBuf,
    out: BufWriter<File>,
    columns: usize,
    /// The row being formatted, kept between rows.
    line: String,
}

impl CsvWriter {
    /// Creates (or truncates) `path`, making its parent folders, and writes the header.
    pub fn create<S: AsRef<str>>(path: &Path, header: &[S]) -> Result<Self, IoError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| file_error(dir, e))?;
        }
        let file = File::create(path).map_err(|e| file_error(path, e))?;
        let mut writer = Self {
            path: path.to_path_buf(),
            out: BufWriter::new(file),
            columns: header.len(),
            line: String::new(),
        };
        for (i, name) in header.iter().enumerate() {
            if i > 0 {
                writer.line.push(',');
            }
            writer.line.push_str(name.as_ref());
        }
        writer.write_line()?;
        Ok(writer)
    }

    /// Writes one row; its length must match the header.
    pub fn row(&mut self, values: &[f64]) -> Result<(), IoError> {
        if values.len() != self.columns {
            return Err(IoError::Format {
                path: self.path.clone(),
                message: format!(
                    "row has {} values for {} columns",
                    values.len(),
                    self.columns
                ),
            });
        }
        // Each number as `format!("{v}")` writes it, into one buffer: no
        // string a value.
        self.line.clear();
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.line.push(',');
            }
            push_number(&mut self.line, *v);
        }
        self.write_line()
    }

    /// Writes the buffered line and its newline, and flushes.
    fn write_line(&mut self) -> Result<(), IoError> {
        self.line.push('\n');
        self.out
            .write_all(self.line.as_bytes())
            .and_then(|_| self.out.flush())
            .map_err(|e| file_error(&self.path, e))
    }
}

/// Appends `v` as `format!("{v}")` writes it (the shortest digits that read
/// back as `v`, positional, no exponent: `1`, `-0`, `0.0000001`,
/// `10000000000000000`), byte for byte: the digits from `zmij` (Schubfach,
/// the same shortest, closest digits as the standard library's Grisu with
/// its Dragon fallback, except at exact ties: [`is_decimal_tie`]), laid out
/// as `Display` lays them out. `zmij` writes `[-]d.ddd` or `[-]d[.ddd]e±x`;
/// the pieces are pushed as slices of its text, without parsing digits.
/// Non-finite values and possible ties go through `Display` itself.
pub(crate) fn push_number(out: &mut String, v: f64) {
    if !v.is_finite() || is_decimal_tie(v) {
        // Writing into a String cannot fail.
        let _ = write!(out, "{v}");
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(v);
    let bytes = text.as_bytes();
    // One scan for the point and the exponent's marker.
    let (mut dot, mut marker) = (None, None);
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'.' => dot = Some(i),
            b'e' => {
                marker = Some(i);
                break;
            }
            _ => {}
        }
    }
    let Some(e) = marker else {
        // Positional already: only an integer's `.0` is not `Display`'s.
        out.push_str(text.strip_suffix(".0").unwrap_or(text));
        return;
    };
    // [-]d[.ddd]e[±]x: the first digit is not zero (only zero is, and it
    // has no exponent); v = ±0.D × 10^point with D the mantissa's digits.
    let negative = bytes[0] == b'-';
    let first = usize::from(negative);
    let mut exponent = 0i32;
    let mut minus = false;
    for &b in &bytes[e + 1..] {
        match b {
            b'-' => minus = true,
            b'0'..=b'9' => exponent = 10 * exponent + i32::from(b - b'0'),
            _ => {}
        }
    }
    let point = 1 + if minus { -exponent } else { exponent };
    let (int, rest) = match dot {
        Some(d) => (&text[first..d], &text[d + 1..e]),
        None => (&text[first..e], ""),
    };
    if int.len() != 1 {
        let _ = write!(out, "{v}");
        return;
    }
    let len = 1 + rest.len() as i32;
    if negative {
        out.push('-');
    }
    if point <= 0 {
        out.push_str("0.");
        push_zeros(out, point.unsigned_abs() as usize);
        out.push_str(int);
        out.push_str(rest);
    } else if point < len {
        let (a, b) = rest.split_at(point as usize - 1);
        out.push_str(int);
        out.push_str(a);
        out.push('.');
        out.push_str(b);
    } else {
        out.push_str(int);
        out.push_str(rest);
        push_zeros(out, (point - len) as usize);
    }
}

/// Appends `n` zeros.
fn push_zeros(out: &mut String, mut n: usize) {
    const ZEROS: &str = "0000000000000000000000000000000000000000000000000000000000000000";
    while n > 0 {
        let k = n.min(ZEROS.len());
        out.push_str(&ZEROS[..k]);
        n -= k;
    }
}

/// Whether |v| may be exactly the midpoint of its two shortest decimal
/// candidates, where `zmij` rounds the last digit to even and `Display`
/// rounds it up (2⁻²⁵ = 2.98023223876953125e-8: `…312` against `…313`;
/// 789047698662240.25: `.2` against `.3`). A tie needs a finite decimal
/// expansion of at most 18 significant digits (one more than the shortest
/// digits, which are at most 17): v = m 2ᵉ with m odd and e < 0 has the
/// digits of m 5⁻ᵉ (no factor 10), so −25 ≤ e ≤ −1 and m 5⁻ᵉ < 10¹⁸, an
/// exact test in integers; an integer cannot tie (its exact digits are its
/// shortest below 2⁵³, and above it a midpoint's odd part m 5ᵏ⁺¹ would not
/// fit in 53 bits). The few values it admits (0.25, 1.5, …) go through
/// `Display`.
fn is_decimal_tie(v: f64) -> bool {
    let bits = v.to_bits() & !(1u64 << 63);
    let (biased, fraction) = ((bits >> 52) as i32, bits & ((1u64 << 52) - 1));
    let (mut m, mut e) = match biased {
        0 => (fraction, -1074),
        _ => (fraction | (1u64 << 52), biased - 1075),
    };
    if m == 0 {
        return false;
    }
    let zeros = m.trailing_zeros();
    m >>= zeros;
    e += zeros as i32;
    if !(-25..=-1).contains(&e) {
        return false;
    }
    u128::from(m) * 5u128.pow(e.unsigned_abs()) < 1_000_000_000_000_000_000
}

fn file_error(path: &Path, source: std::io::Error) -> IoError {
    IoError::File {
        path: path.to_path_buf(),
        source,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_rows_round_trip_exactly() {
        let dir = std::env::temp_dir().join(format!("biofish-csv-{}", std::process::id()));
        let path = dir.join("sub/a.csv");
        let mut w = CsvWriter::create(&path, &["t", "x"]).unwrap();
        w.row(&[0.1, 1.0 / 3.0]).unwrap();
        assert!(w.row(&[1.0]).is_err());
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("t,x"));
        let x: f64 = lines
            .next()
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(x, 1.0 / 3.0);
        std::fs::remove_dir_all(dir).unwrap();
    }

    fn text(v: f64) -> String {
        let mut s = String::new();
        push_number(&mut s, v);
        s
    }

    /// The fast formatter writes what `format!("{v}")` writes, byte for
    /// byte: edge values, every power of ten and of two, their neighbours,
    /// and random bit patterns and random values of the outputs' ranges.
    #[test]
    fn numbers_are_written_as_display_writes_them() {
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            1.0 / 3.0,
            1e-7,
            1e16,
            1e15,
            1e17,
            123456789012345680.0,
            2.5,
            0.3,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            5e-324,
            -5e-324,
            2.9802322387695312e-8,
            5.444310685350916e14,
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for e in -330..=310 {
            let p = format!("1e{e}").parse::<f64>().unwrap();
            values.extend([p, -p, p.next_up(), p.next_down(), 3.0 * p, 7.0 * p]);
        }
        for e in -1074..=1023 {
            let p = 2f64.powi(e);
            values.extend([p, p.next_up(), p.next_down()]);
        }
        for i in 0..2000 {
            values.push(f64::from(i));
            values.push(-f64::from(i) * 0.25);
        }
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for _ in 0..200_000 {
            values.push(f64::from_bits(next()));
            // Uniform in [−10, 10) and scaled over the outputs' magnitudes.
            let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let scale = 10f64.powi((next() % 24) as i32 - 12);
            values.push((20.0 * u - 10.0) * scale);
        }
        // Odd 53-bit significands over small negative powers of two: the
        // values whose exact expansions are short enough to tie (−25 ≤ e)
        // and the nearest that are not.
        for e in 1..=40 {
            for _ in 0..2000 {
                let m = (next() >> 11) | 1;
                values.push(m as f64 * 2f64.powi(-e));
                values.push((m >> (next() % 50)) as f64 * 2f64.powi(-e));
            }
        }
        for v in values {
            assert_eq!(text(v), format!("{v}"), "bits {:#x}", v.to_bits());
        }
    }
}
