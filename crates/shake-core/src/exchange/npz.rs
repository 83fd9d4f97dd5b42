//! NumPy `.npz` archives: named arrays (`.npy`, format 1.0) in an
//! uncompressed zip, as `numpy.savez` writes them, so that
//! `numpy.load(path)` reads them without pickle (`allow_pickle=False`):
//! float64 (`<f8`), complex128 (`<c16`) and fixed-width text (`<U`, UTF-32)
//! arrays in C order.
//!
//! The writer streams: each array goes to the output as it is formed
//! (its zip entry's CRC-32 and size follow it in a data descriptor), so a
//! large result is never copied. The archive is bounded to 4 GiB (no
//! zip64): a larger one is an error before the entry that would pass it
//! is written. Layout of shake's archives: the repository's docs/exchange.md.

use crate::{FrequencyResponse, OrderResponse};
use num_complex::Complex64;
use std::io::{self, Write};

/// A frequency response as `frf.npz`: `frequency_hz` (n_f), `response`
/// (n_r names), `input` (n_i names), `frf` (n_f, n_r, n_i complex, the
/// response per unit input) and `unit` (n_r, n_i): the axes and values of
/// `frf.csv`, in its order.
pub fn write_frequency_response<W: Write>(out: W, r: &FrequencyResponse) -> io::Result<W> {
    let ids = r.response_ids();
    let names: Vec<String> = ids.iter().map(|id| id.name(&r.labels)).collect();
    let n_in = r.labels.inputs.len();
    let units: Vec<String> = ids
        .iter()
        .flat_map(|&id| (0..n_in).map(move |j| r.labels.response_unit(id, j).to_string()))
        .collect();
    let mut z = NpzWriter::new(out);
    let n_f = r.frequency_hz.len();
    z.f64s("frequency_hz", &[n_f], r.frequency_hz.iter().copied())?;
    z.texts("response", &[ids.len()], &strs(&names))?;
    z.texts("input", &[n_in], &strs(&r.labels.inputs))?;
    let values = (0..n_f).flat_map(|i| {
        ids.iter()
            .flat_map(move |&id| (0..n_in).map(move |j| r.value(id, i, j)))
    });
    z.complexes("frf", &[n_f, ids.len(), n_in], values)?;
    z.texts("unit", &[ids.len(), n_in], &strs(&units))?;
    z.finish()
}

/// An order response as `order.npz`: `rpm` and `frequency_hz` (n),
/// `order` (a 0-d array), `response` (n_r names), `value` (n, n_r complex
/// amplitudes, `order.csv`'s magnitude and phase) and `unit` (n_r).
pub fn write_order_response<W: Write>(out: W, r: &OrderResponse) -> io::Result<W> {
    let labels = r.labels();
    let ids = r.unit_response().response_ids();
    let names: Vec<String> = ids.iter().map(|id| id.name(labels)).collect();
    let units: Vec<&str> = ids.iter().map(|id| id.si_unit(labels)).collect();
    let n = r.rpm.len();
    let mut z = NpzWriter::new(out);
    z.f64s("rpm", &[n], r.rpm.iter().copied())?;
    z.f64s("frequency_hz", &[n], r.frequency_hz.iter().copied())?;
    z.f64s("order", &[], [r.order])?;
    z.texts("response", &[ids.len()], &strs(&names))?;
    let values = (0..n).flat_map(|i| ids.iter().map(move |&id| r.value(id, i)));
    z.complexes("value", &[n, ids.len()], values)?;
    z.texts("unit", &[ids.len()], &units)?;
    z.finish()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// Largest archive, bytes (the zip format without its zip64 extension).
pub const MAX_ARCHIVE_BYTES: u64 = u32::MAX as u64;

/// A zip entry written so far.
struct Entry {
    name: String,
    crc: u32,
    size: u32,
    offset: u32,
}

/// A `.npz` archive being written to `W`.
pub struct NpzWriter<W: Write> {
    out: W,
    offset: u64,
    entries: Vec<Entry>,
}

/// Counts and checksums the bytes of one entry.
struct EntryWriter<'a, W: Write> {
    out: &'a mut W,
    crc: crc32fast::Hasher,
    size: u64,
    limit: u64,
}

impl<W: Write> Write for EntryWriter<'_, W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.size + buf.len() as u64 > self.limit {
            return Err(io::Error::other(format!(
                "the .npz archive would exceed {MAX_ARCHIVE_BYTES} bytes (4 GiB, zip without \
                 zip64): write a coarser grid or fewer responses"
            )));
        }
        let n = self.out.write(buf)?;
        self.crc.update(&buf[..n]);
        self.size += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

const DOS_TIME: u16 = 0;
/// 1980-01-01, the zip epoch (the archive says no time of its own).
const DOS_DATE: u16 = 0x21;
/// General-purpose flags: sizes and CRC in a data descriptor after the data.
const FLAGS: u16 = 0x0008;

fn bad(message: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, message)
}

impl<W: Write> NpzWriter<W> {
    /// An empty archive on `out`.
    pub fn new(out: W) -> Self {
        NpzWriter {
            out,
            offset: 0,
            entries: Vec::new(),
        }
    }

    /// Array `name` of float64 values, `shape` in C order.
    pub fn f64s(
        &mut self,
        name: &str,
        shape: &[usize],
        values: impl IntoIterator<Item = f64>,
    ) -> io::Result<()> {
        self.array(name, "<f8", shape, |w| {
            let mut n = 0usize;
            for v in values {
                w.write_all(&v.to_le_bytes())?;
                n += 1;
            }
            Ok(n)
        })
    }

    /// Array `name` of complex128 values, `shape` in C order.
    pub fn complexes(
        &mut self,
        name: &str,
        shape: &[usize],
        values: impl IntoIterator<Item = Complex64>,
    ) -> io::Result<()> {
        self.array(name, "<c16", shape, |w| {
            let mut n = 0usize;
            for v in values {
                w.write_all(&v.re.to_le_bytes())?;
                w.write_all(&v.im.to_le_bytes())?;
                n += 1;
            }
            Ok(n)
        })
    }

    /// Array `name` of text, `shape` in C order, as NumPy's `<U` with the
    /// width of the longest value (at least 1).
    pub fn texts(&mut self, name: &str, shape: &[usize], values: &[&str]) -> io::Result<()> {
        let width = values
            .iter()
            .map(|v| v.chars().count())
            .max()
            .unwrap_or(0)
            .max(1);
        self.array(name, &format!("<U{width}"), shape, |w| {
            for v in values {
                let mut n = 0;
                for c in v.chars() {
                    w.write_all(&(c as u32).to_le_bytes())?;
                    n += 1;
                }
                for _ in n..width {
                    w.write_all(&[0; 4])?;
                }
            }
            Ok(values.len())
        })
    }

    /// Writes one entry `name.npy`: its header for `descr` and `shape`,
    /// then `data`, which returns how many values it wrote (checked
    /// against the shape).
    fn array(
        &mut self,
        name: &str,
        descr: &str,
        shape: &[usize],
        data: impl FnOnce(&mut EntryWriter<'_, W>) -> io::Result<usize>,
    ) -> io::Result<()> {
        if name.is_empty() || !name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_') {
            return Err(bad(format!(
                "array name `{name}`: letters, digits and _ only"
            )));
        }
        let file = format!("{name}.npy");
        let offset = u32::try_from(self.offset).map_err(|_| bad("archive too large".into()))?;
        // Local file header, sizes in the data descriptor.
        let mut head = Vec::with_capacity(30 + file.len());
        head.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        head.extend_from_slice(&20u16.to_le_bytes());
        head.extend_from_slice(&FLAGS.to_le_bytes());
        head.extend_from_slice(&0u16.to_le_bytes()); // stored
        head.extend_from_slice(&DOS_TIME.to_le_bytes());
        head.extend_from_slice(&DOS_DATE.to_le_bytes());
        head.extend_from_slice(&[0; 12]); // CRC, sizes: in the descriptor
        head.extend_from_slice(&(file.len() as u16).to_le_bytes());
        head.extend_from_slice(&0u16.to_le_bytes());
        head.extend_from_slice(file.as_bytes());
        self.out.write_all(&head)?;
        self.offset += head.len() as u64;

        let mut entry = EntryWriter {
            out: &mut self.out,
            crc: crc32fast::Hasher::new(),
            size: 0,
            limit: MAX_ARCHIVE_BYTES.saturating_sub(self.offset + 1024),
        };
        entry.write_all(&npy_header(descr, shape))?;
        let n = data(&mut entry)?;
        let expected: usize = shape.iter().product();
        if n != expected {
            return Err(io::Error::other(format!(
                "internal error: array `{name}` has {n} values, its shape {shape:?} {expected}"
            )));
        }
        let (crc, size) = (entry.crc.finalize(), entry.size as u32);
        let mut descriptor = Vec::with_capacity(16);
        descriptor.extend_from_slice(&0x0807_4b50u32.to_le_bytes());
        descriptor.extend_from_slice(&crc.to_le_bytes());
        descriptor.extend_from_slice(&size.to_le_bytes());
        descriptor.extend_from_slice(&size.to_le_bytes());
        self.out.write_all(&descriptor)?;
        self.offset += u64::from(size) + descriptor.len() as u64;
        self.entries.push(Entry {
            name: file,
            crc,
            size,
            offset,
        });
        Ok(())
    }

    /// Writes the central directory and returns the output.
    pub fn finish(mut self) -> io::Result<W> {
        let start = self.offset;
        let mut dir = Vec::new();
        for e in &self.entries {
            dir.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
            dir.extend_from_slice(&20u16.to_le_bytes()); // made by
            dir.extend_from_slice(&20u16.to_le_bytes()); // needed
            dir.extend_from_slice(&FLAGS.to_le_bytes());
            dir.extend_from_slice(&0u16.to_le_bytes());
            dir.extend_from_slice(&DOS_TIME.to_le_bytes());
            dir.extend_from_slice(&DOS_DATE.to_le_bytes());
            dir.extend_from_slice(&e.crc.to_le_bytes());
            dir.extend_from_slice(&e.size.to_le_bytes());
            dir.extend_from_slice(&e.size.to_le_bytes());
            dir.extend_from_slice(&(e.name.len() as u16).to_le_bytes());
            dir.extend_from_slice(&[0; 8]); // extra, comment, disk, internal attributes
            dir.extend_from_slice(&0u32.to_le_bytes()); // external attributes
            dir.extend_from_slice(&e.offset.to_le_bytes());
            dir.extend_from_slice(e.name.as_bytes());
        }
        let n = u16::try_from(self.entries.len()).map_err(|_| bad("too many arrays".into()))?;
        let too_large = || bad("archive too large".into());
        let size = u32::try_from(dir.len()).map_err(|_| too_large())?;
        let start = u32::try_from(start).map_err(|_| too_large())?;
        dir.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
        dir.extend_from_slice(&[0; 4]); // this disk, the directory's disk
        dir.extend_from_slice(&n.to_le_bytes());
        dir.extend_from_slice(&n.to_le_bytes());
        dir.extend_from_slice(&size.to_le_bytes());
        dir.extend_from_slice(&start.to_le_bytes());
        dir.extend_from_slice(&0u16.to_le_bytes());
        self.out.write_all(&dir)?;
        self.out.flush()?;
        Ok(self.out)
    }
}

/// The `.npy` 1.0 header: magic, version, length, and the dict padded with
/// spaces to a multiple of 64 bytes, ending in a newline.
fn npy_header(descr: &str, shape: &[usize]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let shape = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    let total = 10 + dict.len() + 1;
    dict.push_str(&" ".repeat((64 - total % 64) % 64));
    dict.push('\n');
    let mut out = Vec::with_capacity(10 + dict.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_headers_align_to_64_bytes() {
        for shape in [&[][..], &[3], &[591, 40, 6]] {
            let h = npy_header("<c16", shape);
            assert_eq!(h.len() % 64, 0);
            assert_eq!(*h.last().unwrap(), b'\n');
        }
        let h = npy_header("<f8", &[3]);
        assert!(String::from_utf8_lossy(&h).contains("'shape': (3,), }"));
    }

    #[test]
    fn a_wrong_count_or_name_is_an_error() {
        let mut w = NpzWriter::new(Vec::new());
        assert!(w.f64s("x", &[3], [1.0, 2.0]).is_err());
        let mut w = NpzWriter::new(Vec::new());
        assert!(w.f64s("a.b", &[1], [1.0]).is_err());
    }
}
