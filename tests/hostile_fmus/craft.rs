//! Zip archives written byte by byte, as a hostile tool may write them: entries whose
//! names leave the folder, links, an index that lies about sizes, and a zip bomb of
//! deflated zeros that costs a few MB to write and would unpack to more than 2 GiB.
//! (Archives of fewer than 65,535 entries and 4 GiB only: no 64-bit records.)

use std::io::{Read, Write};
use std::path::Path;

/// One entry: its name, compression method (0 stored, 8 deflated), the CRC-32 and
/// uncompressed size its headers declare, its bytes as stored, and a Unix mode.
pub struct Entry {
    pub name: String,
    pub method: u16,
    pub crc: u32,
    pub size: u64,
    pub data: Vec<u8>,
    pub unix_mode: Option<u32>,
}

impl Entry {
    /// A file stored uncompressed.
    pub fn stored(name: &str, bytes: &[u8]) -> Entry {
        Entry {
            name: name.into(),
            method: 0,
            crc: crc32(bytes),
            size: bytes.len() as u64,
            data: bytes.to_vec(),
            unix_mode: None,
        }
    }

    /// A symbolic link to `target`, as Info-ZIP stores one.
    pub fn symlink(name: &str, target: &str) -> Entry {
        Entry {
            unix_mode: Some(0o120777),
            ..Entry::stored(name, target.as_bytes())
        }
    }

    /// `1 + 258 * matches` zero bytes, deflated (13 bits for every 258 bytes); its
    /// headers tell the truth.
    pub fn zeros(name: &str, matches: u64) -> Entry {
        let n = 1 + 258 * matches;
        Entry {
            name: name.into(),
            method: 8,
            crc: crc32_of_zeros(n),
            size: n,
            data: deflated_zeros(matches),
            unix_mode: None,
        }
    }
}

/// Every entry of the archive `fmu` as it is stored (compressed bytes, declared CRC and
/// size).
pub fn entries_of(fmu: &Path) -> Vec<Entry> {
    let mut z = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    (0..z.len())
        .map(|i| {
            let mut f = z.by_index_raw(i).unwrap();
            let mut data = vec![];
            f.read_to_end(&mut data).unwrap();
            Entry {
                name: f.name().to_string(),
                method: match f.compression() {
                    zip::CompressionMethod::Stored => 0,
                    zip::CompressionMethod::Deflated => 8,
                    other => panic!("{other:?}"),
                },
                crc: f.crc32(),
                size: f.size(),
                data,
                unix_mode: None,
            }
        })
        .collect()
}

/// Writes `entries` as a zip archive at `path`.
pub fn write(path: &Path, entries: &[Entry]) {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut offset = 0u64;
    let mut central = vec![];
    let u16le = |v: &mut Vec<u8>, x: u16| v.extend_from_slice(&x.to_le_bytes());
    let u32le = |v: &mut Vec<u8>, x: u32| v.extend_from_slice(&x.to_le_bytes());
    let to32 = |x: u64| u32::try_from(x).expect("no 64-bit records here");
    for e in entries {
        let mut local = vec![];
        u32le(&mut local, 0x0403_4b50);
        u16le(&mut local, 20);
        u16le(&mut local, 0);
        u16le(&mut local, e.method);
        u16le(&mut local, 0);
        u16le(&mut local, 0x21);
        u32le(&mut local, e.crc);
        u32le(&mut local, to32(e.data.len() as u64));
        u32le(&mut local, to32(e.size));
        u16le(&mut local, e.name.len() as u16);
        u16le(&mut local, 0);
        local.extend_from_slice(e.name.as_bytes());
        out.write_all(&local).unwrap();
        out.write_all(&e.data).unwrap();
        u32le(&mut central, 0x0201_4b50);
        u16le(
            &mut central,
            if e.unix_mode.is_some() {
                3 << 8 | 20
            } else {
                20
            },
        );
        u16le(&mut central, 20);
        u16le(&mut central, 0);
        u16le(&mut central, e.method);
        u16le(&mut central, 0);
        u16le(&mut central, 0x21);
        u32le(&mut central, e.crc);
        u32le(&mut central, to32(e.data.len() as u64));
        u32le(&mut central, to32(e.size));
        u16le(&mut central, e.name.len() as u16);
        u16le(&mut central, 0);
        u16le(&mut central, 0);
        u16le(&mut central, 0);
        u16le(&mut central, 0);
        u32le(&mut central, e.unix_mode.map_or(0, |m| m << 16));
        u32le(&mut central, to32(offset));
        central.extend_from_slice(e.name.as_bytes());
        offset += (local.len() + e.data.len()) as u64;
    }
    let mut end = vec![];
    u32le(&mut end, 0x0605_4b50);
    u16le(&mut end, 0);
    u16le(&mut end, 0);
    u16le(&mut end, entries.len() as u16);
    u16le(&mut end, entries.len() as u16);
    u32le(&mut end, to32(central.len() as u64));
    u32le(&mut end, to32(offset));
    u16le(&mut end, 0);
    out.write_all(&central).unwrap();
    out.write_all(&end).unwrap();
    out.flush().unwrap();
}

/// CRC-32 (the zip one), a bit at a time.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 == 1 {
                (c >> 1) ^ 0xEDB8_8320
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// CRC-32 of `n` zero bytes without reading them: a zero byte maps the register
/// linearly (a 32×32 matrix over GF(2)), and the n-th power comes by squaring.
pub fn crc32_of_zeros(n: u64) -> u32 {
    fn times(m: &[u32; 32], v: u32) -> u32 {
        (0..32).filter(|i| v >> i & 1 == 1).fold(0, |r, i| r ^ m[i])
    }
    fn square(m: &[u32; 32]) -> [u32; 32] {
        std::array::from_fn(|i| times(m, m[i]))
    }
    // One zero bit: bit 0 out brings the polynomial in, every other bit shifts down.
    let bit: [u32; 32] = std::array::from_fn(|i| if i == 0 { 0xEDB8_8320 } else { 1 << (i - 1) });
    let mut power = square(&square(&square(&bit)));
    let (mut register, mut k) = (!0u32, n);
    while k > 0 {
        if k & 1 == 1 {
            register = times(&power, register);
        }
        power = square(&power);
        k >>= 1;
    }
    !register
}

/// A raw deflate stream of `1 + 258 * matches` zeros: one fixed-Huffman block, a
/// literal 0, then matches of length 258 at distance 1.
pub fn deflated_zeros(matches: u64) -> Vec<u8> {
    struct Bits {
        out: Vec<u8>,
        acc: u64,
        n: u32,
    }
    impl Bits {
        /// `n` bits of `v`, least significant first.
        fn put(&mut self, v: u64, n: u32) {
            self.acc |= v << self.n;
            self.n += n;
            while self.n >= 8 {
                self.out.push(self.acc as u8);
                self.acc >>= 8;
                self.n -= 8;
            }
        }
        /// A Huffman code of `n` bits, most significant first.
        fn code(&mut self, code: u64, n: u32) {
            let reversed = (0..n).fold(0, |r, i| r << 1 | (code >> i & 1));
            self.put(reversed, n);
        }
    }
    let mut b = Bits {
        out: Vec::with_capacity((matches * 13 / 8 + 16) as usize),
        acc: 0,
        n: 0,
    };
    b.put(1, 1); // the last block
    b.put(1, 2); // fixed Huffman codes
    b.code(0x30, 8); // literal 0
                     // Length 258 is symbol 285 (8 bits, 0xC5); distance 1 is code 0 (5 bits).
    let pair = {
        let r = |code: u64, n: u32| (0..n).fold(0u64, |r, i| r << 1 | (code >> i & 1));
        r(0xC5, 8) | r(0, 5) << 8
    };
    for _ in 0..matches {
        b.put(pair, 13);
    }
    b.code(0, 7); // end of block (symbol 256)
    b.put(0, 7);
    b.out
}
