//! Image files for `sds reproject`, `sds.read_image` and `sds.write_image` (crates/sds-python
//! calls it; no Python here, so cargo-fuzz can call the decoders: [`decode_bytes`]).
//!
//! Reading: the format is guessed from the content (the extension only when the content says
//! nothing); the header is decoded first and the pixel count checked against a limit *before*
//! the pixel buffer is allocated, so a file whose header claims 200000 x 200000 pixels is refused
//! at once (a decompression bomb). Pixels are decoded straight into the buffer that becomes the
//! numpy array (no copy). [`read`] takes a file, [`decode_bytes`] memory, with the same limits
//! and the same messages. Sample types: u8, u16 and f32 (OpenEXR, Radiance HDR, float TIFF).
//!
//! Writing: the format follows the extension (.png .jpg/.jpeg .tif/.tiff .exr .hdr). The file is
//! written to a temporary file in the same folder and renamed over the target when complete, so
//! a failure never leaves a half-written file, and an existing file is replaced atomically. PNG
//! uses fast compression (fdeflate) streamed chunk by chunk, so memory stays at the image itself.
//!
//! Errors are sentences for people ([`FileError`]).

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Cursor, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

pub mod banded;

use image::{ColorType, ExtendedColorType, ImageDecoder, ImageEncoder, ImageReader, Limits};

/// A problem with a file, as a sentence that names it; with the kind of the OS's error where the
/// file or its folder could not be opened, read or written (missing, no permission, a folder),
/// `None` where the file is there but its content or name is wrong (corrupt, truncated, empty,
/// too large, an unknown extension). The Python binding raises the matching OSError or a
/// ValueError from it.
#[derive(Debug)]
pub struct FileError(pub String, pub Option<std::io::ErrorKind>);

impl From<String> for FileError {
    fn from(s: String) -> Self {
        FileError(s, None)
    }
}

/// `what` (a sentence that names the file), then the OS's reason, keeping its kind.
pub(crate) fn io_err(what: &str, e: &std::io::Error) -> FileError {
    FileError(format!("{what}: {}", io_text(e)), Some(e.kind()))
}

/// Default limit of decoded pixels: 16384 x 16384 (a 1 GiB RGBA8 image).
pub const DEFAULT_MAX_PIXELS: u64 = 1 << 28;

/// Decoded samples.
pub enum Samples {
    U8(Vec<u8>),
    U16(Vec<u16>),
    F32(Vec<f32>),
}

/// Borrowed samples.
#[derive(Clone, Copy)]
pub enum SamplesRef<'a> {
    U8(&'a [u8]),
    U16(&'a [u16]),
    F32(&'a [f32]),
    F64(&'a [f64]),
}

pub struct Decoded {
    pub width: usize,
    pub height: usize,
    pub channels: usize,
    pub samples: Samples,
    pub format: &'static str,
}

fn format_name(f: image::ImageFormat) -> &'static str {
    use image::ImageFormat as F;
    match f {
        F::Png => "PNG",
        F::Jpeg => "JPEG",
        F::Tiff => "TIFF",
        F::OpenExr => "OpenEXR",
        F::Hdr => "Radiance HDR",
        _ => "image",
    }
}

const READABLE: &str = "PNG, JPEG, TIFF, OpenEXR or Radiance HDR";

pub(crate) fn show(path: &Path) -> String {
    format!("'{}'", path.display())
}

/// Read an image file with a limit on its pixel count.
pub fn read(path: &Path, max_pixels: u64) -> Result<Decoded, FileError> {
    decode(open_reader(path)?, &show(path), max_pixels)
}

/// A reader of the file at `path` (missing files, folders and empty files are sentences), its
/// format from the extension until the content says otherwise.
pub(crate) fn open_reader(path: &Path) -> Result<ImageReader<BufReader<File>>, FileError> {
    let p = show(path);
    let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => FileError(format!("cannot read {p}: there is no such file"), Some(e.kind())),
        std::io::ErrorKind::PermissionDenied => FileError(format!("cannot read {p}: permission denied"), Some(e.kind())),
        _ => io_err(&format!("cannot read {p}"), &e),
    })?;
    if meta.is_dir() {
        return Err(FileError(format!("cannot read {p}: it is a folder, not an image file"), Some(std::io::ErrorKind::IsADirectory)));
    }
    if meta.len() == 0 {
        return Err(format!("cannot read {p}: the file is empty").into());
    }
    let file = File::open(path).map_err(|e| io_err(&format!("cannot read {p}"), &e))?;
    let mut reader = ImageReader::new(BufReader::with_capacity(1 << 16, file));
    if let Ok(f) = image::ImageFormat::from_path(path) {
        reader.set_format(f);
    }
    Ok(reader)
}

/// Decode an image held in memory, with the limits and messages of [`read`] (for fuzzing and
/// for callers that have the bytes already). The format comes from the content alone.
pub fn decode_bytes(bytes: &[u8], max_pixels: u64) -> Result<Decoded, FileError> {
    let p = "the image data";
    if bytes.is_empty() {
        return Err(format!("cannot read {p}: it is empty").into());
    }
    decode(ImageReader::new(Cursor::new(bytes)), p, max_pixels)
}

/// The header of the image behind `reader` (its format already guessed): (format name, width,
/// height, colour type), with the pixel count checked against `max_pixels`; no pixel decoded.
pub(crate) fn header_decoder<R: BufRead + Seek>(reader: ImageReader<R>, p: &str, max_pixels: u64) -> Result<(&'static str, usize, usize, ColorType), FileError> {
    let (decoder, fname) = header(reader, p, max_pixels)?;
    let (w, h) = decoder.dimensions();
    Ok((fname, w as usize, h as usize, decoder.color_type()))
}

/// Open the decoder of `reader` (format guessed) and check its pixel count: the decoder and
/// the format's name.
fn header<'a, R: BufRead + Seek + 'a>(reader: ImageReader<R>, p: &str, max_pixels: u64) -> Result<(impl ImageDecoder + 'a, &'static str), FileError> {
    let Some(format) = reader.format() else {
        return Err(format!("cannot read {p}: it is not a {READABLE} image").into());
    };
    let fname = format_name(format);
    if fname == "image" {
        return Err(format!("cannot read {p}: it is a {format:?} image; sds reads {READABLE}").into());
    }
    // The JPEG decoder fills a truncated file's missing scans with grey without a word: check
    // that the image's data ends with its end-of-image marker.
    let mut reader = if format == image::ImageFormat::Jpeg {
        let mut inner = reader.into_inner();
        let complete = jpeg_is_complete(&mut inner).map_err(|e| io_err(&format!("cannot read {p}"), &e))?;
        if !complete {
            return Err(format!("cannot read {p}: the JPEG file is truncated (its end-of-image marker is missing)").into());
        }
        inner.seek(std::io::SeekFrom::Start(0)).map_err(|e| io_err(&format!("cannot read {p}"), &e))?;
        ImageReader::with_format(inner, format)
    } else {
        reader
    };
    // Headers and metadata only until the pixel count has been checked.
    let mut header_limits = Limits::default();
    header_limits.max_alloc = Some(256 << 20);
    reader.limits(header_limits);
    let decoder = reader.into_decoder().map_err(|e| decode_error(p, fname, e))?;
    let (w, h) = decoder.dimensions();
    let pixels = w as u64 * h as u64;
    if pixels == 0 {
        return Err(format!("cannot read {p}: its header says it has {w} x {h} pixels").into());
    }
    if pixels > max_pixels {
        return Err(format!(
            "refusing {p}: its header claims {w} x {h} pixels ({}), more than the limit of {} \
             (a guard against decompression bombs); raise the limit with --max-pixels {pixels} \
             (max_pixels= in Python) if the file is genuine",
            megapixels(pixels),
            megapixels(max_pixels)
        )
        .into());
    }
    Ok((decoder, fname))
}

/// The decoder behind [`read`] and [`decode_bytes`]; `p` names the source in messages.
fn decode<R: BufRead + Seek>(reader: ImageReader<R>, p: &str, max_pixels: u64) -> Result<Decoded, FileError> {
    let reader = reader.with_guessed_format().map_err(|e| io_err(&format!("cannot read {p}"), &e))?;
    let (mut decoder, fname) = header(reader, p, max_pixels)?;
    let (w, h) = decoder.dimensions();
    let pixels = w as u64 * h as u64;
    let ct = decoder.color_type();
    let channels = ct.channel_count() as usize;
    let total = decoder.total_bytes();
    let mut limits = Limits::default();
    limits.max_alloc = Some(total.saturating_mul(2).saturating_add(256 << 20));
    decoder.set_limits(limits).map_err(|e| decode_error(p, fname, e))?;
    let n = pixels as usize * channels;
    let (w, h) = (w as usize, h as usize);
    let samples = match ct {
        ColorType::L8 | ColorType::La8 | ColorType::Rgb8 | ColorType::Rgba8 => {
            let mut v = alloc::<u8>(n, p)?;
            decoder.read_image(&mut v).map_err(|e| decode_error(p, fname, e))?;
            Samples::U8(v)
        }
        ColorType::L16 | ColorType::La16 | ColorType::Rgb16 | ColorType::Rgba16 => {
            let mut v = alloc::<u16>(n, p)?;
            decoder.read_image(bytemuck::cast_slice_mut(&mut v)).map_err(|e| decode_error(p, fname, e))?;
            Samples::U16(v)
        }
        ColorType::Rgb32F | ColorType::Rgba32F => {
            let mut v = alloc::<f32>(n, p)?;
            decoder.read_image(bytemuck::cast_slice_mut(&mut v)).map_err(|e| decode_error(p, fname, e))?;
            Samples::F32(v)
        }
        other => return Err(format!("cannot read {p}: its pixel type {other:?} is not supported").into()),
    };
    Ok(Decoded { width: w, height: h, channels, samples, format: fname })
}

/// Does the JPEG stream end its image with an EOI marker (FF D9)? Cheap when the file ends
/// with it (trailing zero padding allowed); otherwise (data appended after the image, as motion
/// photos do, or a cut file) the marker segments are walked to the first scan at the top level
/// (so a thumbnail inside APP1 does not count) and the rest is searched for the marker, which
/// entropy-coded data cannot contain (every FF there is followed by 00 or a restart marker).
fn jpeg_is_complete<R: std::io::Read + Seek>(r: &mut R) -> std::io::Result<bool> {
    use std::io::{Read, SeekFrom};
    let len = r.seek(SeekFrom::End(0))?;
    let tail_len = len.min(4096);
    r.seek(SeekFrom::Start(len - tail_len))?;
    let mut tail = vec![0u8; tail_len as usize];
    r.read_exact(&mut tail)?;
    let end = tail.iter().rposition(|&b| b != 0).map_or(0, |i| i + 1);
    if end >= 2 && tail[end - 2] == 0xFF && tail[end - 1] == 0xD9 {
        return Ok(true);
    }
    r.seek(SeekFrom::Start(0))?;
    let mut data = Vec::new();
    r.take(len).read_to_end(&mut data)?;
    // Marker segments from SOI to the first SOS.
    let mut i = 2;
    while i + 4 <= data.len() {
        if data[i] != 0xFF {
            return Ok(false);
        }
        let marker = data[i + 1];
        if marker == 0xFF {
            i += 1; // fill byte
            continue;
        }
        let seg = u16::from_be_bytes([data[i + 2], data[i + 3]]) as usize;
        i += 2 + seg;
        if marker == 0xDA {
            break;
        }
    }
    Ok(i < data.len() && data[i..].windows(2).any(|w| w == [0xFF, 0xD9]))
}

fn alloc<T: Default + Clone>(n: usize, p: &str) -> Result<Vec<T>, FileError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| format!("cannot read {p}: not enough memory for its {n} samples"))?;
    v.resize(n, T::default());
    Ok(v)
}

pub(crate) fn megapixels(n: u64) -> String {
    if n >= 10_000_000 {
        format!("{} megapixels", n / 1_000_000)
    } else {
        format!("{:.1} megapixels", n as f64 / 1e6)
    }
}

pub(crate) fn io_text(e: &std::io::Error) -> String {
    let s = e.to_string();
    // "No such file or directory (os error 2)" -> "no such file or directory"
    let s = s.split(" (os error").next().unwrap_or(&s).to_string();
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_lowercase().collect::<String>() + c.as_str(),
        None => s,
    }
}

fn decode_error(p: &str, fname: &str, e: image::ImageError) -> FileError {
    use image::ImageError as E;
    let detail = match &e {
        E::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            return FileError::from(format!("cannot read {p}: the {fname} file is truncated (it ends before its last pixel)"))
        }
        E::IoError(io) => io_text(io),
        E::Limits(l) => {
            return FileError::from(format!("cannot read {p}: decoding it would take more memory than allowed ({l})"))
        }
        E::Unsupported(u) => return FileError::from(format!("cannot read {p}: this kind of {fname} is not supported ({u})")),
        other => other.to_string(),
    };
    let lower = detail.to_lowercase();
    if lower.contains("eof") || lower.contains("end of file") || lower.contains("truncat") || lower.contains("no more data") {
        return FileError::from(format!("cannot read {p}: the {fname} file is truncated ({})", detail.trim_end_matches('.')));
    }
    FileError::from(format!("cannot read {p}: it is not a valid {fname} file ({})", detail.trim_end_matches('.')))
}

/// The output formats, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutFormat {
    Png,
    Jpeg,
    Tiff,
    Exr,
    Hdr,
}

impl OutFormat {
    pub fn from_path(path: &Path) -> Result<OutFormat, FileError> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        Ok(match ext.as_str() {
            "png" => OutFormat::Png,
            "jpg" | "jpeg" => OutFormat::Jpeg,
            "tif" | "tiff" => OutFormat::Tiff,
            "exr" => OutFormat::Exr,
            "hdr" => OutFormat::Hdr,
            _ => {
                return Err(format!(
                    "cannot write {}: the file name must end in .png, .jpg, .jpeg, .tif, .tiff, .exr or .hdr (the format follows it)",
                    show(path)
                )
                .into())
            }
        })
    }

    pub fn has_alpha(self) -> bool {
        matches!(self, OutFormat::Png | OutFormat::Tiff | OutFormat::Exr)
    }
}

static TEMP_COUNTER: AtomicUsize = AtomicUsize::new(0);

/// Removes the temporary file unless the write completed.
struct TempFile(Option<PathBuf>);

impl Drop for TempFile {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// Check that `path` can be written: a known extension, and a folder that exists.
pub fn check_output(path: &Path) -> Result<OutFormat, FileError> {
    let format = OutFormat::from_path(path)?;
    let p = show(path);
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match std::fs::metadata(&dir) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => return Err(FileError(format!("cannot write {p}: {} is not a folder", show(&dir)), Some(std::io::ErrorKind::NotADirectory))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(FileError(format!("cannot write {p}: the folder {} does not exist", show(&dir)), Some(e.kind())))
        }
        Err(e) => return Err(io_err(&format!("cannot write {p}: the folder {}", show(&dir)), &e)),
    }
    if path.is_dir() {
        return Err(FileError(format!("cannot write {p}: it is a folder"), Some(std::io::ErrorKind::IsADirectory)));
    }
    Ok(format)
}

/// Write through a temporary file in the same folder, renamed over `path` when complete.
pub(crate) fn atomic_write<F>(path: &Path, body: F) -> Result<(), FileError>
where
    F: FnOnce(&mut BufWriter<File>) -> Result<(), String>,
{
    let p = show(path);
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(
        ".{name}.{}-{}.sds-tmp",
        std::process::id(),
        TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let file = File::options().write(true).create_new(true).open(&tmp).map_err(|e| match e.kind() {
        std::io::ErrorKind::PermissionDenied => FileError(format!("cannot write {p}: permission denied in the folder {}", show(&dir)), Some(e.kind())),
        _ => io_err(&format!("cannot write {p}"), &e),
    })?;
    let mut guard = TempFile(Some(tmp.clone()));
    let mut w = BufWriter::with_capacity(1 << 20, file);
    body(&mut w).map_err(|e| format!("cannot write {p}: {e}"))?;
    let file = w.into_inner().map_err(|e| io_err(&format!("cannot write {p}"), e.error()))?;
    // Keep the permissions of a file that is replaced.
    if let Ok(m) = std::fs::metadata(path) {
        let _ = file.set_permissions(m.permissions());
    }
    drop(file);
    std::fs::rename(&tmp, path).map_err(|e| io_err(&format!("cannot write {p}"), &e))?;
    guard.0 = None;
    Ok(())
}

pub(crate) fn enc_err<E: std::fmt::Display>(e: E) -> String {
    let s = e.to_string();
    let s = s.split(" (os error").next().unwrap_or(&s).to_string();
    s.trim_end_matches('.').to_string()
}

/// Write an image (`height` rows of `width` pixels of `channels` samples) to `path`, in the
/// format of its extension. `matte` (0..1 per colour channel) is what alpha is composited over
/// for formats without alpha (JPEG, HDR). Floats are written to PNG and JPEG clamped to 0..1.
pub fn write(path: &Path, width: usize, height: usize, channels: usize, data: SamplesRef<'_>, matte: &[f64]) -> Result<(), FileError> {
    let format = check_output(path)?;
    let p = show(path);
    if width == 0 || height == 0 {
        return Err(format!("cannot write {p}: the image has no pixels ({width} x {height})").into());
    }
    if !(1..=4).contains(&channels) {
        return Err(format!("cannot write {p}: image files hold 1 to 4 channels (grey, grey+alpha, RGB, RGBA), not {channels}").into());
    }
    if width > u32::MAX as usize || height > u32::MAX as usize {
        return Err(format!("cannot write {p}: {width} x {height} pixels is too large for an image file").into());
    }
    let (w, h) = (width as u32, height as u32);
    match format {
        OutFormat::Png => {
            let depth16 = !matches!(data, SamplesRef::U8(_));
            atomic_write(path, |out| write_png(out, w, h, channels, data, depth16).map_err(enc_err))
        }
        OutFormat::Jpeg => {
            let (rgb, ch) = to_u8_opaque(data, channels, matte);
            let ct = if ch == 1 { ExtendedColorType::L8 } else { ExtendedColorType::Rgb8 };
            atomic_write(path, |out| {
                image::codecs::jpeg::JpegEncoder::new_with_quality(out, 92).write_image(&rgb, w, h, ct).map_err(enc_err)
            })
        }
        OutFormat::Tiff => {
            // Strips of about 64 kB (read back by windows in little memory, see banded.rs).
            fn bands<T: banded::BandSample>(path: &Path, w: usize, h: usize, ch: usize, v: &[T]) -> Result<(), FileError> {
                let rows = ((1 << 20) / (w * ch * std::mem::size_of::<T>())).max(1);
                banded::write_bands::<T>(path, w, h, ch, rows, &mut |j0, j1, b| {
                    b.copy_from_slice(&v[j0 * w * ch..j1 * w * ch]);
                    Ok(())
                })
            }
            match data {
                SamplesRef::U8(v) => bands(path, width, height, channels, v),
                SamplesRef::U16(v) => bands(path, width, height, channels, v),
                SamplesRef::F32(v) => bands(path, width, height, channels, v),
                SamplesRef::F64(v) => bands(path, width, height, channels, v),
            }
        }
        OutFormat::Exr => {
            let mut f = to_f32(data);
            let mut ch = channels;
            if ch <= 2 {
                f = expand_grey(SamplesRef::F32(&f), ch).to_f32_vec();
                ch += 2;
            }
            let ct = if ch == 3 { ExtendedColorType::Rgb32F } else { ExtendedColorType::Rgba32F };
            atomic_write(path, |out| {
                image::codecs::openexr::OpenExrEncoder::new(out)
                    .write_image(bytemuck::cast_slice(&f), w, h, ct)
                    .map_err(enc_err)
            })
        }
        OutFormat::Hdr => {
            let f = to_f32(data);
            let (f, ch) = composite(&f, channels, matte, 1.0);
            let f = if ch == 1 { f.iter().flat_map(|&v| [v, v, v]).collect() } else { f };
            atomic_write(path, |out| {
                image::codecs::hdr::HdrEncoder::new(out)
                    .write_image(bytemuck::cast_slice(&f), w, h, ExtendedColorType::Rgb32F)
                    .map_err(enc_err)
            })
        }
    }
}

/// Owned converted samples.
pub(crate) enum Owned {
    U8(Vec<u8>),
    U16(Vec<u16>),
    F32(Vec<f32>),
}

impl Owned {
    fn as_ref(&self) -> SamplesRef<'_> {
        match self {
            Owned::U8(v) => SamplesRef::U8(v),
            Owned::U16(v) => SamplesRef::U16(v),
            Owned::F32(v) => SamplesRef::F32(v),
        }
    }
    fn to_f32_vec(self) -> Vec<f32> {
        match self {
            Owned::F32(v) => v,
            o => to_f32(o.as_ref()),
        }
    }
}

/// Grey (+ alpha) to RGB (+ alpha); floats become f32.
pub(crate) fn expand_grey(data: SamplesRef<'_>, channels: usize) -> Owned {
    fn go<T: Copy>(v: &[T], ch: usize) -> Vec<T> {
        let mut out = Vec::with_capacity(v.len() / ch * (ch + 2));
        for px in v.chunks_exact(ch) {
            out.extend_from_slice(&[px[0], px[0], px[0]]);
            if ch == 2 {
                out.push(px[1]);
            }
        }
        out
    }
    match data {
        SamplesRef::U8(v) => Owned::U8(go(v, channels)),
        SamplesRef::U16(v) => Owned::U16(go(v, channels)),
        SamplesRef::F32(v) => Owned::F32(go(v, channels)),
        SamplesRef::F64(v) => Owned::F32(go(&to_f32(SamplesRef::F64(v)), channels)),
    }
}

pub(crate) fn to_f32(data: SamplesRef<'_>) -> Vec<f32> {
    match data {
        SamplesRef::U8(v) => v.iter().map(|&x| x as f32 / 255.0).collect(),
        SamplesRef::U16(v) => v.iter().map(|&x| x as f32 / 65535.0).collect(),
        SamplesRef::F32(v) => v.to_vec(),
        SamplesRef::F64(v) => v.iter().map(|&x| x as f32).collect(),
    }
}

/// Composite the alpha (last of 2 or 4 channels) over `matte`; other channel counts unchanged.
fn composite(v: &[f32], ch: usize, matte: &[f64], max: f32) -> (Vec<f32>, usize) {
    if ch != 2 && ch != 4 {
        return (v.to_vec(), ch);
    }
    let colour = ch - 1;
    let m: Vec<f32> = (0..colour).map(|k| matte.get(k).copied().unwrap_or(0.0) as f32 * max).collect();
    let mut out = Vec::with_capacity(v.len() / ch * colour);
    for px in v.chunks_exact(ch) {
        let a = (px[colour] / max).clamp(0.0, 1.0);
        for k in 0..colour {
            out.push(px[k] * a + m[k] * (1.0 - a));
        }
    }
    (out, colour)
}

/// 8-bit samples without alpha (JPEG): converted, alpha composited over the matte.
fn to_u8_opaque(data: SamplesRef<'_>, channels: usize, matte: &[f64]) -> (Vec<u8>, usize) {
    let needs_float = !matches!(data, SamplesRef::U8(_)) || channels == 2 || channels == 4;
    if !needs_float {
        if let SamplesRef::U8(v) = data {
            return (v.to_vec(), channels);
        }
    }
    let f = to_f32(data);
    let (f, ch) = composite(&f, channels, matte, 1.0);
    (f.iter().map(|&x| (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8).collect(), ch)
}

fn write_png<W: Write>(out: &mut W, w: u32, h: u32, ch: usize, data: SamplesRef<'_>, depth16: bool) -> Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(out, w, h);
    enc.set_color(match ch {
        1 => png::ColorType::Grayscale,
        2 => png::ColorType::GrayscaleAlpha,
        3 => png::ColorType::Rgb,
        _ => png::ColorType::Rgba,
    });
    enc.set_depth(if depth16 { png::BitDepth::Sixteen } else { png::BitDepth::Eight });
    enc.set_compression(png::Compression::Fast);
    enc.set_filter(png::Filter::Paeth);
    let mut writer = enc.write_header()?;
    {
        let mut stream = writer.stream_writer_with_size(1 << 20)?;
        png_rows(&mut stream, data, w as usize * ch)?;
        stream.finish()?;
    }
    writer.finish()
}

/// Rows of `row` samples into a PNG stream: 8-bit as they are, others as 16-bit big-endian
/// (floats clamped to 0..1), one row at a time.
pub(crate) fn png_rows<W: Write>(stream: &mut W, data: SamplesRef<'_>, row: usize) -> std::io::Result<()> {
    if let SamplesRef::U8(v) = data {
        return stream.write_all(v);
    }
    let mut buf = vec![0u8; row * 2];
    let rows = match data {
        SamplesRef::U8(v) => v.len(),
        SamplesRef::U16(v) => v.len(),
        SamplesRef::F32(v) => v.len(),
        SamplesRef::F64(v) => v.len(),
    } / row.max(1);
    for r in 0..rows {
        let range = r * row..(r + 1) * row;
        match data {
            SamplesRef::U16(v) => {
                for (b, &x) in buf.chunks_exact_mut(2).zip(&v[range]) {
                    b.copy_from_slice(&x.to_be_bytes());
                }
            }
            SamplesRef::F32(v) => {
                for (b, &x) in buf.chunks_exact_mut(2).zip(&v[range]) {
                    b.copy_from_slice(&((x.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16).to_be_bytes());
                }
            }
            SamplesRef::F64(v) => {
                for (b, &x) in buf.chunks_exact_mut(2).zip(&v[range]) {
                    b.copy_from_slice(&((x.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16).to_be_bytes());
                }
            }
            SamplesRef::U8(_) => unreachable!(),
        }
        stream.write_all(&buf)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A PNG whose header claims w x h RGB pixels, followed by a few bytes of pixel data.
    fn png_header(w: u32, h: u32) -> Vec<u8> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        let mut writer = enc.write_header().unwrap();
        writer.write_chunk(png::chunk::IDAT, &[0x78, 0x01, 0, 0, 0]).unwrap();
        drop(writer);
        out
    }

    fn png_file(w: u32, h: u32) -> Vec<u8> {
        let mut out = Vec::new();
        let data: Vec<u8> = (0..w * h * 3).map(|i| (i * 7) as u8).collect();
        write_png(&mut out, w, h, 3, SamplesRef::U8(&data), false).unwrap();
        out
    }

    #[test]
    fn a_decompression_bomb_is_refused_from_its_header() {
        let bomb = png_header(200_000, 200_000);
        assert!(bomb.len() < 100);
        let e = decode_bytes(&bomb, DEFAULT_MAX_PIXELS).err().unwrap().0;
        assert!(e.contains("200000 x 200000") && e.contains("--max-pixels 40000000000"), "{e}");
        // A limit raised above the claim gets past the check, to the missing pixels.
        let small = png_header(3000, 2000);
        assert!(decode_bytes(&small, 5_000_000).err().unwrap().0.contains("refusing"));
        let e = decode_bytes(&small, 6_000_000).err().unwrap().0;
        assert!(e.starts_with("cannot read the image data") && !e.contains("refusing"), "{e}");
    }

    #[test]
    fn empty_truncated_and_corrupt_data_are_sentences() {
        assert!(decode_bytes(&[], 100).err().unwrap().0.contains("empty"));
        assert!(decode_bytes(b"hello, world", 100).err().unwrap().0.contains("not a PNG, JPEG"));
        let good = png_file(16, 8);
        let d = decode_bytes(&good, 1000).unwrap();
        assert_eq!((d.width, d.height, d.channels, d.format), (16, 8, 3, "PNG"));
        let e = decode_bytes(&good[..good.len() - 30], 1000).err().unwrap().0;
        assert!(e.contains("truncated") || e.contains("not a valid PNG"), "{e}");
        let mut bad = good.clone();
        for b in &mut bad[60..80] {
            *b ^= 0x5a;
        }
        let e = decode_bytes(&bad, 1000).err().unwrap().0;
        assert!(e.starts_with("cannot read the image data:"), "{e}");
    }

    #[test]
    fn a_truncated_jpeg_is_an_error_and_appended_data_is_not() {
        let mut jpg = Vec::new();
        let data: Vec<u8> = (0..64 * 32 * 3).map(|i| (i % 251) as u8).collect();
        image::codecs::jpeg::JpegEncoder::new_with_quality(&mut jpg, 90)
            .write_image(&data, 64, 32, ExtendedColorType::Rgb8)
            .unwrap();
        assert!(decode_bytes(&jpg, 10_000).is_ok());
        let e = decode_bytes(&jpg[..jpg.len() * 2 / 3], 10_000).err().unwrap().0;
        assert!(e.contains("JPEG file is truncated"), "{e}");
        let mut appended = jpg.clone();
        appended.extend_from_slice(b"ftypmp42 and a video after the image");
        assert!(decode_bytes(&appended, 10_000).is_ok());
        let mut padded = jpg.clone();
        padded.extend_from_slice(&[0; 100]);
        assert!(decode_bytes(&padded, 10_000).is_ok());
    }

    #[test]
    fn files_round_trip_and_missing_files_are_named() {
        let dir = std::env::temp_dir().join(format!("sds-image-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let data: Vec<u16> = (0..12 * 6 * 4).map(|i| (i * 911) as u16).collect();
        for name in ["a.png", "a.tif"] {
            let path = dir.join(name);
            write(&path, 12, 6, 4, SamplesRef::U16(&data), &[0.0; 3]).unwrap();
            let d = read(&path, 1000).unwrap();
            match d.samples {
                Samples::U16(v) => assert_eq!(v, data, "{name}"),
                _ => panic!("{name}: not 16 bit"),
            }
        }
        let e = read(&dir.join("missing.png"), 1000).err().unwrap().0;
        assert!(e.contains("missing.png") && e.contains("no such file"), "{e}");
        let e = write(&dir.join("nofolder/a.png"), 12, 6, 4, SamplesRef::U16(&data), &[0.0; 3]).err().unwrap().0;
        assert!(e.contains("does not exist"), "{e}");
        // No temporary files are left behind.
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left.len(), 2, "{left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
