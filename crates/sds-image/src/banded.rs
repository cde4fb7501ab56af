//! Images larger than memory: a TIFF read by windows (only the strips or tiles a window
//! touches are decoded, through a bounded cache), PNG and TIFF written band by band, and
//! [`reproject_file`], which joins them to `sds::raster::Banded` so that `sds reproject` runs
//! in bounded memory.

use std::collections::{HashMap, VecDeque};
use std::fs::File;
use std::io::{BufReader, Seek, Write};
use std::path::Path;

use sds::raster::{Banded, Options, RasterError, Sample, Space, Window};
use tiff::decoder::{ChunkType, Decoder, DecodingSampleType};
use tiff::tags::Tag;

use crate::{atomic_write, check_output, enc_err, expand_grey, io_err, megapixels, png_rows, show, to_f32, FileError, OutFormat, Owned, SamplesRef};

/// A sample type that can be written band by band.
pub trait BandSample: Sample + bytemuck::Pod + Default {
    /// The numpy name (uint8, uint16, float32, float64).
    const NAME: &'static str;
    fn samples(v: &[Self]) -> SamplesRef<'_>;
}

macro_rules! band_sample {
    ($t:ty, $name:expr, $variant:ident) => {
        impl BandSample for $t {
            const NAME: &'static str = $name;
            fn samples(v: &[Self]) -> SamplesRef<'_> {
                SamplesRef::$variant(v)
            }
        }
    };
}
band_sample!(u8, "uint8", U8);
band_sample!(u16, "uint16", U16);
band_sample!(f32, "float32", F32);
band_sample!(f64, "float64", F64);

/// What the header of an image file says, without decoding a pixel.
#[derive(Clone, Debug)]
pub struct Header {
    pub format: &'static str,
    pub width: usize,
    pub height: usize,
    pub channels: usize,
    /// The decoded sample type: uint8, uint16 or float32.
    pub sample: &'static str,
    /// Why the file cannot be read by windows (None: it can, a TIFF of the kinds below).
    pub not_windowed: Option<String>,
}

impl Header {
    /// Bytes of the decoded image.
    pub fn bytes(&self) -> u64 {
        let size = if self.sample == "uint8" { 1 } else if self.sample == "uint16" { 2 } else { 4 };
        self.width as u64 * self.height as u64 * self.channels as u64 * size
    }
}

/// The header of an image file (any readable format), with the pixel count checked against
/// `max_pixels` as [`crate::read`] checks it.
pub fn probe(path: &Path, max_pixels: u64) -> Result<Header, FileError> {
    let p = show(path);
    let reader = crate::open_reader(path)?;
    let reader = reader.with_guessed_format().map_err(|e| io_err(&format!("cannot read {p}"), &e))?;
    let format = reader.format();
    let decoder = match crate::header_decoder(reader, &p, max_pixels) {
        Ok(d) => d,
        Err(e) => return Err(e),
    };
    let (fname, w, h, ct) = decoder;
    let sample = match ct.bytes_per_pixel() / ct.channel_count() {
        1 => "uint8",
        2 => "uint16",
        _ => "float32",
    };
    let mut header = Header { format: fname, width: w, height: h, channels: ct.channel_count() as usize, sample, not_windowed: None };
    if format != Some(image::ImageFormat::Tiff) {
        header.not_windowed = Some(format!("{fname} files cannot be read by windows"));
        return Ok(header);
    }
    match TiffWindows::open(path, max_pixels, u64::MAX) {
        Ok(t) if t.channels == header.channels && t.sample == sample => {}
        Ok(_) => header.not_windowed = Some("its samples are not plain grey, grey+alpha, RGB or RGBA".into()),
        Err(e) => header.not_windowed = Some(e.0.split(": ").skip(1).collect::<Vec<_>>().join(": ")),
    }
    Ok(header)
}

/// A TIFF file read by windows: only the strips or tiles that a window touches are decoded,
/// and decoded chunks are kept in a cache of bounded size (neighbouring windows share them).
pub struct TiffWindows {
    decoder: Decoder<BufReader<File>>,
    name: String,
    pub width: usize,
    pub height: usize,
    pub channels: usize,
    /// uint8, uint16 or float32.
    pub sample: &'static str,
    sample_bytes: usize,
    /// Chunk size in pixels, and chunks across the image.
    cw: usize,
    chh: usize,
    across: usize,
    cache: HashMap<u32, Vec<u8>>,
    order: VecDeque<u32>,
    cached: u64,
    cache_limit: u64,
    /// Chunks decoded so far (a measure of the work).
    pub decoded: usize,
}

impl TiffWindows {
    /// Open a TIFF for windowed reading: grey, grey+alpha, RGB or RGBA, 8 or 16-bit unsigned or
    /// 32-bit float samples, chunky (interleaved); strips or tiles, any compression the `tiff`
    /// crate decodes. Decoded chunks are cached up to `cache_bytes` (at least one chunk).
    pub fn open(path: &Path, max_pixels: u64, cache_bytes: u64) -> Result<TiffWindows, FileError> {
        let p = show(path);
        let file = File::open(path).map_err(|e| io_err(&format!("cannot read {p}"), &e))?;
        let bad = |e: tiff::TiffError| FileError::from(format!("cannot read {p}: it is not a valid TIFF file ({})", enc_err(e)));
        let mut decoder = Decoder::new(BufReader::with_capacity(1 << 16, file)).map_err(bad)?;
        let (w, h) = decoder.dimensions().map_err(bad)?;
        let pixels = w as u64 * h as u64;
        if pixels > max_pixels {
            return Err(format!(
                "refusing {p}: its header claims {w} x {h} pixels ({}), more than the limit of {} (a guard against decompression bombs); raise the limit with --max-pixels {pixels} (max_pixels= in Python) if the file is genuine",
                megapixels(pixels),
                megapixels(max_pixels)
            )
            .into());
        }
        let planar = decoder.find_tag_unsigned::<u16>(Tag::PlanarConfiguration).map_err(bad)?.unwrap_or(1);
        if planar != 1 {
            return Err(format!("cannot read {p} by windows: its samples are stored plane by plane (planar configuration 2)").into());
        }
        let channels = match decoder.colortype().map_err(bad)? {
            tiff::ColorType::Gray(_) => 1,
            tiff::ColorType::GrayA(_) => 2,
            tiff::ColorType::RGB(_) => 3,
            tiff::ColorType::RGBA(_) => 4,
            other => return Err(format!("cannot read {p} by windows: its colour type {other:?} is not grey, grey+alpha, RGB or RGBA").into()),
        };
        let layout = decoder.image_chunk_buffer_layout(0).map_err(bad)?;
        let (sample, sample_bytes) = match layout.sample_type {
            Some(DecodingSampleType::U8) => ("uint8", 1),
            Some(DecodingSampleType::U16) => ("uint16", 2),
            Some(DecodingSampleType::F32) if channels >= 3 => ("float32", 4),
            other => return Err(format!("cannot read {p} by windows: its samples ({other:?}) are not 8 or 16-bit unsigned or 32-bit float RGB(A)").into()),
        };
        let (cw, chh) = decoder.chunk_dimensions();
        let (cw, chh) = (cw as usize, chh as usize);
        if cw == 0 || chh == 0 {
            return Err(format!("cannot read {p}: its strips or tiles have no pixels").into());
        }
        let across = match decoder.get_chunk_type() {
            ChunkType::Strip => 1,
            ChunkType::Tile => (w as usize).div_ceil(cw),
        };
        Ok(TiffWindows {
            decoder,
            name: p,
            width: w as usize,
            height: h as usize,
            channels,
            sample,
            sample_bytes,
            cw,
            chh,
            across,
            cache: HashMap::new(),
            order: VecDeque::new(),
            cached: 0,
            cache_limit: cache_bytes,
            decoded: 0,
        })
    }

    /// Bytes of one decoded strip or tile (at most).
    pub fn chunk_bytes(&self) -> u64 {
        (self.cw * self.chh * self.channels * self.sample_bytes) as u64
    }

    /// The window's pixels into `out` (row-major, `win.pixels() * channels` samples of the
    /// file's sample type; `T` must be it).
    pub fn read<T: bytemuck::Pod>(&mut self, win: &Window, out: &mut [T]) -> Result<(), FileError> {
        let out: &mut [u8] = bytemuck::cast_slice_mut(out);
        let px = self.channels * self.sample_bytes;
        if win.col + win.width > self.width || win.row + win.height > self.height || out.len() != win.pixels() * px {
            return Err(format!("cannot read {}: the window {win:?} does not fit the image or the buffer", self.name).into());
        }
        let (cw, chh) = (self.cw, self.chh);
        for ty in win.row / chh..(win.row + win.height).div_ceil(chh) {
            for tx in win.col / cw.min(self.width)..(win.col + win.width).div_ceil(cw.min(self.width)) {
                let (tx, index) = if self.across == 1 { (0, ty as u32) } else { (tx, (ty * self.across + tx) as u32) };
                self.load(index)?;
                let chunk = &self.cache[&index];
                // The chunk's data is as wide as the chunk, less the padding at the right edge.
                let data_w = cw.min(self.width - tx * cw);
                let (c0, c1) = (win.col.max(tx * cw), (win.col + win.width).min(tx * cw + data_w));
                let (r0, r1) = (win.row.max(ty * chh), (win.row + win.height).min(ty * chh + chh).min(self.height));
                for r in r0..r1 {
                    let src = ((r - ty * chh) * data_w + (c0 - tx * cw)) * px;
                    let dst = ((r - win.row) * win.width + (c0 - win.col)) * px;
                    out[dst..dst + (c1 - c0) * px].copy_from_slice(&chunk[src..src + (c1 - c0) * px]);
                }
                if self.across == 1 {
                    break;
                }
            }
        }
        Ok(())
    }

    fn load(&mut self, index: u32) -> Result<(), FileError> {
        if self.cache.contains_key(&index) {
            return Ok(());
        }
        let p = &self.name;
        let layout = self.decoder.image_chunk_buffer_layout(index).map_err(|e| format!("cannot read {p}: it is not a valid TIFF file ({})", enc_err(e)))?;
        let mut buf = Vec::new();
        buf.try_reserve_exact(layout.len).map_err(|_| format!("cannot read {p}: not enough memory for one of its strips or tiles ({} bytes)", layout.len))?;
        buf.resize(layout.len, 0u8);
        self.decoder.read_chunk_bytes(index, &mut buf).map_err(|e| match e {
            tiff::TiffError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => format!("cannot read {p}: the TIFF file is truncated (it ends before its last pixel)"),
            e => format!("cannot read {p}: it is not a valid TIFF file ({})", enc_err(e)),
        })?;
        self.decoded += 1;
        while self.cached + buf.len() as u64 > self.cache_limit {
            let Some(old) = self.order.pop_front() else { break };
            if let Some(v) = self.cache.remove(&old) {
                self.cached -= v.len() as u64;
            }
        }
        self.cached += buf.len() as u64;
        self.order.push_back(index);
        self.cache.insert(index, buf);
        Ok(())
    }
}

/// Write an image of `height` rows band by band: `fill(j0, j1, band)` fills rows j0..j1
/// (`band_rows` at a time, the last band shorter) and the band is encoded before the next is
/// asked for, so memory stays at one band. PNG (8 or 16-bit as [`crate::write`]) and TIFF
/// (strips of `band_rows` rows; BigTIFF past 4 GB) only; written atomically as [`crate::write`].
pub fn write_bands<T: BandSample>(
    path: &Path,
    width: usize,
    height: usize,
    channels: usize,
    band_rows: usize,
    fill: &mut dyn FnMut(usize, usize, &mut [T]) -> Result<(), String>,
) -> Result<(), FileError> {
    let format = check_output(path)?;
    let p = show(path);
    if width == 0 || height == 0 || width > u32::MAX as usize || height > u32::MAX as usize {
        return Err(format!("cannot write {p}: {width} x {height} pixels cannot be an image file").into());
    }
    if !(1..=4).contains(&channels) {
        return Err(format!("cannot write {p}: image files hold 1 to 4 channels, not {channels}").into());
    }
    let mut band_rows = band_rows.clamp(1, height);
    // TIFF strips of about 64 kB (so that the file is read back by windows in little memory);
    // a band is whole strips.
    let strip_rows = (65536 / (width * channels * std::mem::size_of::<T>())).clamp(1, band_rows);
    if format == OutFormat::Tiff {
        band_rows = band_rows / strip_rows * strip_rows;
    }
    let mut buf = Vec::new();
    buf.try_reserve_exact(band_rows * width * channels).map_err(|_| format!("cannot write {p}: not enough memory for a band of {band_rows} rows"))?;
    buf.resize(band_rows * width * channels, T::default());
    let mut bands = |each: &mut dyn FnMut(&[T]) -> Result<(), String>| -> Result<(), String> {
        for j0 in (0..height).step_by(band_rows) {
            let j1 = (j0 + band_rows).min(height);
            let band = &mut buf[..(j1 - j0) * width * channels];
            fill(j0, j1, band)?;
            each(band)?;
        }
        Ok(())
    };
    let (w, h) = (width as u32, height as u32);
    match format {
        OutFormat::Png => atomic_write(path, |out| {
            let mut enc = png::Encoder::new(out, w, h);
            enc.set_color([png::ColorType::Grayscale, png::ColorType::GrayscaleAlpha, png::ColorType::Rgb, png::ColorType::Rgba][channels - 1]);
            enc.set_depth(if T::NAME == "uint8" { png::BitDepth::Eight } else { png::BitDepth::Sixteen });
            enc.set_compression(png::Compression::Fast);
            enc.set_filter(png::Filter::Paeth);
            let mut writer = enc.write_header().map_err(enc_err)?;
            let mut stream = writer.stream_writer_with_size(1 << 20).map_err(enc_err)?;
            bands(&mut |band| png_rows(&mut stream, T::samples(band), width * channels).map_err(enc_err))?;
            stream.finish().map_err(enc_err)?;
            writer.finish().map_err(enc_err)
        }),
        OutFormat::Tiff => atomic_write(path, |out| {
            let big = (width * height * channels * std::mem::size_of::<T>()) as u64 > 4_000_000_000;
            if big {
                tiff_bands(tiff::encoder::TiffEncoder::new_big(out).map_err(enc_err)?, w, h, channels, T::NAME, strip_rows, &mut |each| bands(&mut |b| each(T::samples(b))))
            } else {
                tiff_bands(tiff::encoder::TiffEncoder::new(out).map_err(enc_err)?, w, h, channels, T::NAME, strip_rows, &mut |each| bands(&mut |b| each(T::samples(b))))
            }
        }),
        _ => Err(format!("cannot write {p} band by band: only PNG and TIFF are written a band at a time; write a .png or .tif").into()),
    }
}

type EachBand<'a> = dyn FnMut(&mut dyn FnMut(SamplesRef<'_>) -> Result<(), String>) -> Result<(), String> + 'a;

/// The TIFF of [`write_bands`], in strips of `strip_rows` rows (each band whole strips):
/// grey+alpha as RGBA, float grey as RGB, f64 as f32.
fn tiff_bands<W: Write + Seek, K: tiff::encoder::TiffKind>(
    mut enc: tiff::encoder::TiffEncoder<W, K>,
    w: u32,
    h: u32,
    channels: usize,
    sample: &str,
    strip_rows: usize,
    bands: &mut EachBand<'_>,
) -> Result<(), String> {
    use tiff::encoder::colortype as ct;
    let float = sample.starts_with("float");
    let expand = channels == 2 || (channels == 1 && float);
    let ch = if expand { channels + 2 } else { channels };
    let prepare = |band: SamplesRef<'_>| -> Owned {
        if expand {
            expand_grey(band, channels)
        } else {
            match band {
                SamplesRef::U8(v) => Owned::U8(v.to_vec()),
                SamplesRef::U16(v) => Owned::U16(v.to_vec()),
                SamplesRef::F32(v) => Owned::F32(v.to_vec()),
                SamplesRef::F64(_) => Owned::F32(to_f32(band)),
            }
        }
    };
    macro_rules! strips {
        ($c:ty, $variant:ident) => {{
            let mut image = enc.new_image::<$c>(w, h).map_err(enc_err)?;
            image.rows_per_strip(strip_rows as u32).map_err(enc_err)?;
            let strip = strip_rows * w as usize * ch;
            bands(&mut |band| match prepare(band) {
                Owned::$variant(v) => v.chunks(strip).try_for_each(|s| image.write_strip(s).map_err(enc_err)),
                _ => unreachable!(),
            })?;
            image.finish().map_err(enc_err)
        }};
    }
    match (sample, ch) {
        ("uint8", 1) => strips!(ct::Gray8, U8),
        ("uint8", 3) => strips!(ct::RGB8, U8),
        ("uint8", _) => strips!(ct::RGBA8, U8),
        ("uint16", 1) => strips!(ct::Gray16, U16),
        ("uint16", 3) => strips!(ct::RGB16, U16),
        ("uint16", _) => strips!(ct::RGBA16, U16),
        (_, 3) => strips!(ct::RGB32Float, F32),
        _ => strips!(ct::RGBA32Float, F32),
    }
}

/// `sds reproject` in bounded memory: IN (a TIFF, read by windows) in `from` into OUT (PNG or
/// TIFF, written by bands) in `to`, `size` = (width, height), using about `memory` bytes for
/// the band, its coordinates, the source window and the chunk cache together. `progress` is
/// called with (rows done, rows in all) after each band. The pixels are those of the in-memory
/// path, bit for bit.
#[allow(clippy::too_many_arguments)]
pub fn reproject_file(
    input: &Path,
    output: &Path,
    from: &Space,
    to: &Space,
    size: (usize, usize),
    opts: &Options,
    memory: u64,
    max_pixels: u64,
    progress: Option<&dyn Fn(usize, usize)>,
) -> Result<(), FileError> {
    let reader = TiffWindows::open(input, max_pixels, 0)?;
    let job = FileJob { input, output, from, to, size, opts, memory, progress };
    match reader.sample {
        "uint8" => run::<u8>(&job, reader),
        "uint16" => run::<u16>(&job, reader),
        _ => run::<f32>(&job, reader),
    }
}

/// The arguments of [`reproject_file`], for its per-sample-type body.
struct FileJob<'a> {
    input: &'a Path,
    output: &'a Path,
    from: &'a Space,
    to: &'a Space,
    size: (usize, usize),
    opts: &'a Options,
    memory: u64,
    progress: Option<&'a dyn Fn(usize, usize)>,
}

fn run<T: BandSample>(job: &FileJob<'_>, mut reader: TiffWindows) -> Result<(), FileError> {
    let FileJob { input, output, from, to, size, opts, memory, progress } = *job;
    let p = show(input);
    let (sw, sh, sc) = (reader.width, reader.height, reader.channels);
    let mut banded = Banded::new((sw, sh, sc), from, size, to, opts).map_err(|e| FileError::from(e.0))?;
    let ts = std::mem::size_of::<T>();
    let dch = banded.channels();
    // A quarter for the band and its coordinates, a quarter for the chunk cache, half for the
    // source window of one tile.
    let per_row = (size.0 * dch * ts + banded.coordinate_bytes_per_row()) as u64;
    let band_rows = ((memory / 4) / per_row.max(1)).clamp(1, size.1 as u64) as usize;
    reader.cache_limit = (memory / 4).max(reader.chunk_bytes());
    if reader.chunk_bytes() > memory / 2 {
        return Err(format!(
            "cannot read {p} within --memory {:.4} MB: each of its strips or tiles takes {:.4} MB decoded; rewrite it as a tiled TIFF (for example 512 x 512 tiles) or raise --memory",
            memory as f64 / 1048576.0,
            reader.chunk_bytes() as f64 / 1048576.0
        )
        .into());
    }
    banded.set_tile_width(band_rows.clamp(64, 1024));
    let max_window = ((memory / 2) / (sc * ts) as u64) as usize;
    let mut fill = |j0: usize, j1: usize, band: &mut [T]| -> Result<(), String> {
        let mut read = |w: &Window, buf: &mut [T]| reader.read(w, buf).map_err(|e| RasterError(e.0));
        banded.render_within(j0, j1, band, max_window, &mut read).map_err(|e| e.0)?;
        if let Some(f) = progress {
            f(j1, size.1);
        }
        Ok(())
    };
    let r = write_bands::<T>(output, size.0, size.1, dch, band_rows, &mut fill);
    // A read error is a sentence about IN already: pass it on without "cannot write OUT".
    r.map_err(|e| match e.0.find("cannot read ") {
        Some(i) => FileError(e.0[i..].to_string(), e.1),
        None => e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{read, write, Samples};

    fn temp_dir(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("sds-banded-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// An uncompressed RGB8 TIFF in tiles of tw x th (padded at the right and bottom edges).
    fn tiled_tiff(path: &Path, w: usize, h: usize, data: &[u8], tw: usize, th: usize) {
        let mut file = std::io::BufWriter::new(File::create(path).unwrap());
        let mut enc = tiff::encoder::TiffEncoder::new(&mut file).unwrap();
        let mut dir = enc.image_directory().unwrap();
        let (mut offsets, mut counts) = (Vec::new(), Vec::new());
        for ty in 0..h.div_ceil(th) {
            for tx in 0..w.div_ceil(tw) {
                let mut tile = vec![0u8; tw * th * 3];
                for r in 0..th.min(h - ty * th) {
                    for c in 0..tw.min(w - tx * tw) {
                        let o = ((ty * th + r) * w + tx * tw + c) * 3;
                        tile[(r * tw + c) * 3..(r * tw + c) * 3 + 3].copy_from_slice(&data[o..o + 3]);
                    }
                }
                offsets.push(dir.write_data(&tile[..]).unwrap() as u32);
                counts.push(tile.len() as u32);
            }
        }
        dir.write_tag(Tag::ImageWidth, w as u32).unwrap();
        dir.write_tag(Tag::ImageLength, h as u32).unwrap();
        dir.write_tag(Tag::BitsPerSample, &[8u16, 8, 8][..]).unwrap();
        dir.write_tag(Tag::Compression, 1u16).unwrap();
        dir.write_tag(Tag::PhotometricInterpretation, 2u16).unwrap();
        dir.write_tag(Tag::SamplesPerPixel, 3u16).unwrap();
        dir.write_tag(Tag::PlanarConfiguration, 1u16).unwrap();
        dir.write_tag(Tag::TileWidth, tw as u32).unwrap();
        dir.write_tag(Tag::TileLength, th as u32).unwrap();
        dir.write_tag(Tag::TileOffsets, &offsets[..]).unwrap();
        dir.write_tag(Tag::TileByteCounts, &counts[..]).unwrap();
        dir.finish().unwrap();
    }

    fn check_windows<T: bytemuck::Pod + PartialEq + std::fmt::Debug + Default>(path: &Path, whole: &[T], w: usize, ch: usize, cache: u64) {
        let mut t = TiffWindows::open(path, 1 << 30, cache).unwrap();
        let h = whole.len() / (w * ch);
        assert_eq!((t.width, t.height, t.channels), (w, h, ch));
        for win in [
            Window { col: 0, row: 0, width: w, height: h },
            Window { col: 3, row: 5, width: 17, height: 9 },
            Window { col: w - 1, row: h - 1, width: 1, height: 1 },
            Window { col: 10, row: 0, width: w - 10, height: 2 },
        ] {
            let mut out = vec![T::default(); win.pixels() * ch];
            t.read(&win, &mut out).unwrap();
            for r in 0..win.height {
                let o = ((win.row + r) * w + win.col) * ch;
                assert_eq!(&out[r * win.width * ch..(r + 1) * win.width * ch], &whole[o..o + win.width * ch], "{win:?} row {r}");
            }
        }
    }

    #[test]
    fn tiffs_are_read_by_windows() {
        let dir = temp_dir("windows");
        let (w, h) = (45, 31);
        let rgb: Vec<u8> = (0..w * h * 3).map(|i| (i * 7 % 251) as u8).collect();
        // Striped (as sds writes them), 8 and 16-bit; the cache smaller than the image.
        let striped = dir.join("s.tif");
        write(&striped, w, h, 3, SamplesRef::U8(&rgb), &[]).unwrap();
        check_windows(&striped, &rgb, w, 3, 1000);
        let deep: Vec<u16> = (0..w * h * 4).map(|i| (i * 977) as u16).collect();
        let p16 = dir.join("d.tif");
        write(&p16, w, h, 4, SamplesRef::U16(&deep), &[]).unwrap();
        check_windows(&p16, &deep, w, 4, 0);
        // Tiled, with padding at the edges.
        let tiled = dir.join("t.tif");
        tiled_tiff(&tiled, w, h, &rgb, 16, 16);
        check_windows(&tiled, &rgb, w, 3, 3000);
        match read(&tiled, 1 << 20).unwrap().samples {
            Samples::U8(v) => assert_eq!(v, rgb),
            _ => panic!(),
        }
        let head = probe(&tiled, 1 << 20).unwrap();
        assert!(head.not_windowed.is_none() && head.bytes() == (w * h * 3) as u64, "{head:?}");
        // Other formats are not read by windows.
        let png = dir.join("a.png");
        write(&png, w, h, 3, SamplesRef::U8(&rgb), &[]).unwrap();
        assert!(probe(&png, 1 << 20).unwrap().not_windowed.unwrap().contains("PNG"));
        assert!(probe(&png, 100).err().unwrap().0.contains("refusing"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bands_are_written_as_the_whole_image_is() {
        let dir = temp_dir("bands");
        let (w, h) = (23, 17);
        let grey_a: Vec<u16> = (0..w * h * 2).map(|i| (i * 3001) as u16).collect();
        let rgbf: Vec<f32> = (0..w * h * 3).map(|i| (i % 97) as f32 / 96.0).collect();
        for name in ["a.png", "a.tif"] {
            let (one, bands) = (dir.join(format!("one-{name}")), dir.join(format!("bands-{name}")));
            write(&one, w, h, 2, SamplesRef::U16(&grey_a), &[]).unwrap();
            write_bands::<u16>(&bands, w, h, 2, 5, &mut |j0, j1, b| {
                b.copy_from_slice(&grey_a[j0 * w * 2..j1 * w * 2]);
                Ok(())
            })
            .unwrap();
            let (a, b) = (read(&one, 1 << 20).unwrap(), read(&bands, 1 << 20).unwrap());
            assert_eq!(a.channels, b.channels);
            match (a.samples, b.samples) {
                (Samples::U16(x), Samples::U16(y)) => assert!(x == y, "{name}"),
                _ => panic!("{name}"),
            }
            write(&one, w, h, 3, SamplesRef::F32(&rgbf), &[]).unwrap();
            write_bands::<f32>(&bands, w, h, 3, 4, &mut |j0, j1, b| {
                b.copy_from_slice(&rgbf[j0 * w * 3..j1 * w * 3]);
                Ok(())
            })
            .unwrap();
            let (a, b) = (read(&one, 1 << 20).unwrap(), read(&bands, 1 << 20).unwrap());
            match (a.samples, b.samples) {
                (Samples::U16(x), Samples::U16(y)) => assert!(x == y, "{name}"),
                (Samples::F32(x), Samples::F32(y)) => assert!(x == y, "{name}"),
                _ => panic!("{name}"),
            }
        }
        // A failed band leaves no file.
        let e = write_bands::<u8>(&dir.join("x.png"), w, h, 3, 4, &mut |j0, _, _| if j0 > 0 { Err("stop".into()) } else { Ok(()) }).err().unwrap().0;
        assert!(e.contains("stop"), "{e}");
        assert!(write_bands::<u8>(&dir.join("x.jpg"), w, h, 3, 4, &mut |_, _, _| Ok(())).err().unwrap().0.contains("only PNG and TIFF"));
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        assert!(!left.iter().any(|n| n.starts_with('.') || n.starts_with("x.")), "{left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_reprojected_in_a_little_memory_is_the_one_reprojected_whole() {
        let dir = temp_dir("file");
        let (w, h) = (256, 128);
        let rgb: Vec<u8> = (0..w * h).flat_map(|i| [(i % w) as u8, (i / w * 2) as u8, (i * 13 % 256) as u8]).collect();
        let input = dir.join("in.tif");
        tiled_tiff(&input, w, h, &rgb, 32, 16);
        for (to, filter, n) in [("quincuncial/stereographic/conformal", "bilinear", 96), ("sphere/lambert", "antialiased", 80), ("equirect", "bicubic", 100)] {
            let to = Space::parse(to).unwrap();
            let opts = Options { filter: sds::raster::Filter::parse(filter).unwrap(), add_alpha: to.is_disc_shaped(), ..Options::default() };
            let size = if to == Space::Equirect { (2 * n, n) } else { (n, n) };
            let dch = 3 + opts.add_alpha as usize;
            let mut whole = vec![0u8; size.0 * size.1 * dch];
            let src = sds::raster::Image { data: &rgb, width: w, height: h, channels: 3 };
            let mut dst = sds::raster::ImageMut { data: &mut whole, width: size.0, height: size.1, channels: dch };
            sds::raster::reproject(&src, &Space::Equirect, &mut dst, &to, &opts, None).unwrap();
            for out in ["out.png", "out.tif"] {
                let out = dir.join(out);
                // 40 kB: bands of a few rows, tiles split to fit the windows (the antialiased
                // footprints at the rim of the disc, near the south pole, need more).
                let calls = std::cell::Cell::new(0);
                let memory = if filter == "antialiased" { 100_000 } else { 40_000 };
                reproject_file(&input, &out, &Space::Equirect, &to, size, &opts, memory, 1 << 20, Some(&|_, _| calls.set(calls.get() + 1))).unwrap();
                assert!(calls.get() > 3);
                match read(&out, 1 << 20).unwrap().samples {
                    Samples::U8(v) => assert!(v == whole, "{} {filter} {}", to.name(), out.display()),
                    _ => panic!(),
                }
            }
        }
        // A source whose strips do not fit the memory is refused with advice.
        let striped = dir.join("s.tif");
        write(&striped, w, h, 3, SamplesRef::U8(&rgb), &[]).unwrap();
        let e = reproject_file(&striped, &dir.join("o.png"), &Space::Equirect, &Space::Equirect, (64, 32), &Options::default(), 1000, 1 << 20, None).err().unwrap().0;
        assert!(e.contains("tiled TIFF"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
