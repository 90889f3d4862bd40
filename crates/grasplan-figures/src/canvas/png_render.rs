//! The PNG of a [`Canvas`]: its SVG document ([`Canvas::to_svg`]) parsed by usvg and rendered
//! by resvg into a tiny-skia pixmap, with the bundled DejaVu Sans as the only font (no system
//! fonts), then encoded as 8-bit RGB (the background is opaque, so the premultiplied pixmap's
//! colours are the straight ones and its alpha is 255 everywhere). resvg's steps are serial
//! and exact in their inputs, so a drawing gives the same bytes on every thread and run.

use super::{Canvas, PngCompression, FONT_TTF};
use resvg::tiny_skia::Pixmap;
use resvg::usvg;
use std::sync::{Arc, OnceLock};

/// Why a drawing could not be rendered: its SVG document was not readable (the canvas writes
/// well-formed documents, so this is a defect) or its size was zero or too large.
#[derive(Debug, thiserror::Error)]
#[error("cannot render the drawing's SVG document: {0}")]
pub struct PngError(String);

/// The font database: the bundled font alone, named for every generic family.
fn fonts() -> Arc<usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut db = usvg::fontdb::Database::new();
            db.load_font_data(FONT_TTF.to_vec());
            let family = db
                .faces()
                .next()
                .and_then(|f| f.families.first())
                .map(|(name, _)| name.clone())
                .unwrap_or_else(|| "DejaVu Sans".to_string());
            db.set_sans_serif_family(family.clone());
            db.set_serif_family(family.clone());
            db.set_monospace_family(family.clone());
            db.set_cursive_family(family.clone());
            db.set_fantasy_family(family);
            Arc::new(db)
        })
        .clone()
}

/// The drawing rendered into a pixmap of its size.
fn pixmap(canvas: &Canvas) -> Result<Pixmap, PngError> {
    let options = usvg::Options {
        font_family: "DejaVu Sans".to_string(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree =
        usvg::Tree::from_str(&canvas.to_svg(), &options).map_err(|e| PngError(e.to_string()))?;
    let (w, h) = (canvas.width.max(1), canvas.height.max(1));
    let mut pixmap =
        Pixmap::new(w, h).ok_or_else(|| PngError(format!("a pixmap of {w} × {h} pixels")))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}

/// RGB rows of the pixmap (alpha dropped: it is 255 under the opaque background).
fn rgb_of(pixmap: &Pixmap) -> Vec<u8> {
    let mut rgb = Vec::with_capacity(pixmap.data().len() / 4 * 3);
    for p in pixmap.data().chunks_exact(4) {
        rgb.extend_from_slice(&p[..3]);
    }
    rgb
}

/// The drawing as RGB rows of its width.
pub(super) fn rgb(canvas: &Canvas) -> Result<Vec<u8>, PngError> {
    Ok(rgb_of(&pixmap(canvas)?))
}

/// The drawing as a PNG file.
pub(super) fn png(canvas: &Canvas, compression: PngCompression) -> Result<Vec<u8>, PngError> {
    let pixmap = pixmap(canvas)?;
    let rgb = rgb_of(&pixmap);
    let mut out = Vec::with_capacity(rgb.len() / 16);
    {
        let mut enc = png::Encoder::new(&mut out, pixmap.width(), pixmap.height());
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        match compression {
            PngCompression::Fast => {
                enc.set_compression(png::Compression::Fast);
                // One cheap filter: the drawings are mostly flat colour.
                enc.set_filter(png::Filter::Up);
            }
            PngCompression::High => {
                enc.set_compression(png::Compression::High);
                enc.set_filter(png::Filter::Adaptive);
            }
        }
        let mut w = enc
            .write_header()
            .map_err(|e| PngError(format!("PNG header: {e}")))?;
        w.write_image_data(&rgb)
            .map_err(|e| PngError(format!("PNG data: {e}")))?;
    }
    Ok(out)
}
