//! Output files, each written atomically (a temporary file in the same folder, then a
//! rename, so that a killed run never leaves a truncated file): CSV tables, ParaView VTK XML
//! particle files (`.vtu`, one per snapshot) with their `.pvd` series, and PNG pictures of
//! the particles coloured by temperature and phase (like the paper's Figure 1).

use crate::{Error, Result};
use floe_kernel::Vector;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// Writes `bytes` to `path` atomically: into `.NAME.tmp` beside it, flushed to disk, then
/// renamed over `path`.
///
/// # Errors
/// [`Error::Io`] naming the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    let mut f = std::fs::File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
    f.write_all(bytes)
        .and_then(|()| f.sync_all())
        .map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// A CSV table: a header line, then one line per row.
pub fn csv_text(header: &str, rows: &[String]) -> String {
    let mut text =
        String::with_capacity(header.len() + 1 + rows.iter().map(|r| r.len() + 1).sum::<usize>());
    text.push_str(header);
    text.push('\n');
    for r in rows {
        text.push_str(r);
        text.push('\n');
    }
    text
}

/// What a particle is, for output and colouring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(i32)]
pub enum Phase {
    /// Water.
    Water = 0,
    /// A fixed wall or the beach.
    Wall = 1,
    /// The piston paddle.
    Paddle = 2,
    /// Ice (a plate).
    Ice = 3,
}

/// The particle fields of one snapshot, all sets together.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParticleFrame {
    /// Positions (m).
    pub position: Vec<Vector<2>>,
    /// Velocities (m/s).
    pub velocity: Vec<Vector<2>>,
    /// Pressure (Pa): the fluid's, or the boundary pressure of walls and solids.
    pub pressure: Vec<f64>,
    /// Density (kg/m³).
    pub density: Vec<f64>,
    /// Temperature (°C).
    pub temperature: Vec<f64>,
    /// Liquid fraction (1 water, 0 ice and walls).
    pub liquid_fraction: Vec<f64>,
    /// Phase of each particle.
    pub phase: Vec<Phase>,
    /// Index of the particle's set (0 fluid, then walls, then structures).
    pub set: Vec<i32>,
    /// Interface force on solid particles (N per unit depth; zero elsewhere).
    pub force: Vec<Vector<2>>,
    /// Free-surface flag of fluid particles (0 or 1).
    pub free_surface: Vec<bool>,
    /// Cauchy stress `(σ_xx, σ_yy, σ_xy)` of elastic-body particles (Pa; zero elsewhere,
    /// `floe_elastic::Structure::cauchy_stress`).
    pub stress: Vec<[f64; 3]>,
}

impl ParticleFrame {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether the frame holds no particle.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// Appends one `DataArray` of `n_comp` components per point, values from `value(i, c)`.
fn data_array(
    xml: &mut String,
    name: &str,
    ty: &str,
    n: usize,
    n_comp: usize,
    value: impl Fn(usize, usize) -> String,
) {
    let _ = write!(
        xml,
        "        <DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{n_comp}\" format=\"ascii\">\n          "
    );
    for i in 0..n {
        for c in 0..n_comp {
            xml.push_str(&value(i, c));
            xml.push(' ');
        }
    }
    xml.push_str("\n        </DataArray>\n");
}

/// The frame as a VTK XML unstructured grid (`.vtu`, ASCII) of vertex cells, with point
/// data `velocity`, `pressure`, `density`, `temperature`, `liquid_fraction`, `phase`, `set`,
/// `force`, `free_surface` and `stress` (`σ_xx, σ_yy, σ_xy`, three components); vectors
/// padded to three components for ParaView.
pub fn vtu_text(frame: &ParticleFrame) -> String {
    let n = frame.len();
    let mut xml = String::with_capacity(200 * n + 1024);
    xml.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n");
    let _ = writeln!(
        xml,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    );
    xml.push_str("      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    let v3 = |v: &[Vector<2>], i: usize, c: usize| {
        if c < 2 {
            format!("{:e}", v[i][c])
        } else {
            "0".into()
        }
    };
    data_array(&mut xml, "velocity", "Float64", n, 3, |i, c| {
        v3(&frame.velocity, i, c)
    });
    data_array(&mut xml, "pressure", "Float64", n, 1, |i, _| {
        format!("{:e}", frame.pressure[i])
    });
    data_array(&mut xml, "density", "Float64", n, 1, |i, _| {
        format!("{:e}", frame.density[i])
    });
    data_array(&mut xml, "temperature", "Float64", n, 1, |i, _| {
        format!("{:e}", frame.temperature[i])
    });
    data_array(&mut xml, "liquid_fraction", "Float64", n, 1, |i, _| {
        format!("{}", frame.liquid_fraction[i])
    });
    data_array(&mut xml, "phase", "Int32", n, 1, |i, _| {
        (frame.phase[i] as i32).to_string()
    });
    data_array(&mut xml, "set", "Int32", n, 1, |i, _| {
        frame.set[i].to_string()
    });
    data_array(&mut xml, "force", "Float64", n, 3, |i, c| {
        v3(&frame.force, i, c)
    });
    data_array(&mut xml, "free_surface", "Int32", n, 1, |i, _| {
        u8::from(frame.free_surface[i]).to_string()
    });
    data_array(&mut xml, "stress", "Float64", n, 3, |i, c| {
        format!("{:e}", frame.stress[i][c])
    });
    xml.push_str("      </PointData>\n      <Points>\n");
    data_array(&mut xml, "position", "Float64", n, 3, |i, c| {
        v3(&frame.position, i, c)
    });
    xml.push_str("      </Points>\n      <Cells>\n");
    data_array(&mut xml, "connectivity", "Int64", n, 1, |i, _| {
        i.to_string()
    });
    data_array(&mut xml, "offsets", "Int64", n, 1, |i, _| {
        (i + 1).to_string()
    });
    data_array(&mut xml, "types", "UInt8", n, 1, |_, _| "1".into());
    xml.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    xml
}

/// A ParaView collection (`.pvd`) of `(time, file)` entries, files relative to the `.pvd`.
pub fn pvd_text(entries: &[(f64, String)]) -> String {
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (t, file) in entries {
        let _ = writeln!(
            xml,
            "    <DataSet timestep=\"{t:e}\" part=\"0\" file=\"{file}\"/>"
        );
    }
    xml.push_str("  </Collection>\n</VTKFile>\n");
    xml
}

/// Colour of a temperature on a blue (cold) → white (0 °C) → red (warm) scale, saturated at
/// `−5 °C` and `25 °C`; ice is drawn lighter than water of the same temperature, walls grey.
fn colour(phase: Phase, temperature: f64) -> [u8; 3] {
    match phase {
        Phase::Wall => [110, 110, 110],
        Phase::Paddle => [60, 60, 60],
        Phase::Water | Phase::Ice => {
            let (lo, hi) = ([40.0, 90.0, 220.0], [200.0, 40.0, 30.0]);
            let white = [235.0, 235.0, 235.0];
            let mix = |a: [f64; 3], b: [f64; 3], s: f64| {
                [0, 1, 2].map(|k| (a[k] + (b[k] - a[k]) * s.clamp(0.0, 1.0)) as u8)
            };
            let c = if temperature < 0.0 {
                mix(white, lo, -temperature / 5.0)
            } else {
                mix(white, hi, temperature / 25.0)
            };
            if phase == Phase::Ice {
                [0, 1, 2].map(|k| (c[k] as u16 + (255 - c[k] as u16) / 2) as u8)
            } else {
                c
            }
        }
    }
}

/// A PNG picture of the frame: each particle a square of its spacing `dx`, coloured by
/// temperature and phase (cold blue, 0 °C white, warm red; ice lighter, walls
/// grey), on a white background, the box `[lo, hi]` mapped to `width` pixels across.
///
/// # Errors
/// [`Error::Invalid`] (key `png`) for an empty box or a width of 0 or above 20 000 pixels.
pub fn png_bytes(
    frame: &ParticleFrame,
    dx: f64,
    lo: Vector<2>,
    hi: Vector<2>,
    width: u32,
) -> Result<Vec<u8>> {
    let span = hi - lo;
    if !(span[0] > 0.0 && span[1] > 0.0) || width == 0 || width > 20_000 {
        return Err(Error::invalid(
            "png",
            format!("box {span:?}, width {width}"),
            "needs a box of positive size and 1..=20000 pixels",
        ));
    }
    let scale = f64::from(width) / span[0];
    let height = ((span[1] * scale).ceil() as u32).clamp(1, 20_000);
    let mut rgb = vec![255u8; (width * height * 3) as usize];
    let half = (0.5 * dx * scale).max(0.5);
    for i in 0..frame.len() {
        let p = frame.position[i];
        let (cx, cy) = ((p[0] - lo[0]) * scale, (hi[1] - p[1]) * scale);
        let c = colour(frame.phase[i], frame.temperature[i]);
        let (x0, x1) = (
            (cx - half).floor().max(0.0) as u32,
            ((cx + half).ceil().max(0.0) as u32).min(width),
        );
        let (y0, y1) = (
            (cy - half).floor().max(0.0) as u32,
            ((cy + half).ceil().max(0.0) as u32).min(height),
        );
        for y in y0..y1 {
            for x in x0..x1 {
                let k = ((y * width + x) * 3) as usize;
                rgb[k..k + 3].copy_from_slice(&c);
            }
        }
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let io = |e: png::EncodingError| Error::io("<png>", std::io::Error::other(e.to_string()));
        let mut w = enc.write_header().map_err(io)?;
        w.write_image_data(&rgb).map_err(io)?;
    }
    Ok(out)
}
