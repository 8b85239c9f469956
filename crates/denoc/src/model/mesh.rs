//! The mesh files of a model's geometry ([`super::Shape::Mesh`]): where a URDF's
//! `<mesh filename>` is ([`resolve`]) and the bounding box of its vertices ([`read_bounds`]),
//! for binary and ASCII STL and Wavefront OBJ.
//!
//! # Where the file is
//!
//! A mesh is looked up from the folder of the model file (the folder of
//! [`crate::Robot::source`]):
//!
//! * `file://PATH` and an absolute path: PATH itself;
//! * a relative path: in the model file's folder;
//! * `package://PKG/REST`: at each level D from the model file's folder up to
//!   [`PACKAGE_LEVELS`] levels above it, `D/PKG/REST`, then `D/REST`; the first that is a
//!   file is the mesh. This finds the layouts of a ROS package (`PKG/urdf/arm.urdf` beside
//!   `PKG/meshes/…`), of a URDF at a package's root, and of a folder of packages
//!   (example-robot-data: `robots/ur_description/urdf/ur5.urdf` with
//!   `package://example-robot-data/robots/ur_description/meshes/…`, three levels up).
//!   `ROS_PACKAGE_PATH` is not read;
//! * a bundled model (source `bundled:NAME`) has no folder: its meshes are not shipped with
//!   denoc, so none is found;
//! * any other scheme (`http://`, `model://`) is not read.
//!
//! # Reading
//!
//! At most [`MAX_MESH_BYTES`], checked before anything is read. The format follows the
//! extension (any case): `.stl` is binary when its size is 84 + 50 × the triangle count its
//! header announces, else ASCII when it starts with `solid` (its `vertex X Y Z` lines); `.obj`
//! is read for its `v X Y Z` lines. Every vertex must be finite; a truncated or malformed file
//! or one without vertices is refused ([`Error::Parse`] naming the file and, in a text
//! format, the line), as is any other format (Collada `.dae`, …).

use crate::{Error, Result};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest mesh file read (bytes): 256 MiB, far above a collision mesh (the usual ones are
/// under 1 MB), small enough to read in a second or two.
pub const MAX_MESH_BYTES: u64 = 256 << 20;

/// Levels above the model file's folder searched for a `package://` mesh.
pub const PACKAGE_LEVELS: usize = 4;

/// Most candidate paths a "not found" message lists.
const LISTED: usize = 4;

/// The mesh file `filename` (as a model writes it) of the model whose source is `source`, by
/// the rule of the module documentation.
///
/// # Errors
/// [`Error::Io`] (kind `NotFound`) naming `filename` with the paths tried, or saying why
/// none could be (a bundled model, a scheme other than `file://` and `package://`).
///
/// ```
/// use denoc::model::mesh;
/// let dir = tempfile::tempdir().unwrap();
/// std::fs::create_dir_all(dir.path().join("arm/meshes")).unwrap();
/// std::fs::create_dir_all(dir.path().join("arm/urdf")).unwrap();
/// std::fs::write(dir.path().join("arm/meshes/link1.stl"), b"").unwrap();
/// let urdf = dir.path().join("arm/urdf/arm.urdf");
/// let found = mesh::resolve("package://arm/meshes/link1.stl", urdf.to_str().unwrap()).unwrap();
/// assert!(found.ends_with("arm/meshes/link1.stl"));
/// // the bundled UR5's meshes are not shipped
/// let ur5 = denoc::model::bundled("ur5").unwrap();
/// assert!(mesh::resolve("package://example-robot-data/robots/ur5.stl", ur5.source()).is_err());
/// ```
pub fn resolve(filename: &str, source: &str) -> Result<PathBuf> {
    let not_found = |why: String| Error::Io {
        path: PathBuf::from(crate::text::truncated(filename, 200)),
        source: std::io::Error::new(std::io::ErrorKind::NotFound, why),
    };
    if let Some(path) = filename.strip_prefix("file://") {
        return existing(PathBuf::from(path)).map_err(not_found);
    }
    let folder = if source.starts_with("bundled:") {
        None
    } else {
        let parent = Path::new(source).parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        Some(std::fs::canonicalize(parent).unwrap_or_else(|_| parent.to_path_buf()))
    };
    let no_folder = || {
        let name = source.trim_start_matches("bundled:");
        not_found(format!("the mesh files of the bundled model '{name}' are not shipped with denoc (load its URDF from a folder that has them)"))
    };
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, rest) = rest.split_once('/').unwrap_or((rest, ""));
        let rest = rest.trim_start_matches('/');
        if package.is_empty() || rest.is_empty() {
            return Err(not_found("a package:// name needs a package and a path: package://PACKAGE/PATH".into()));
        }
        let folder = folder.ok_or_else(no_folder)?;
        let mut tried = Vec::new();
        for level in folder.ancestors().take(PACKAGE_LEVELS + 1) {
            for candidate in [level.join(package).join(rest), level.join(rest)] {
                if candidate.is_file() {
                    return Ok(candidate);
                }
                tried.push(candidate);
            }
        }
        return Err(not_found(looked_for(&tried)));
    }
    if let Some((scheme, _)) = filename.split_once("://") {
        let scheme = crate::text::truncated(scheme, 40);
        return Err(not_found(format!("'{scheme}://' is not read: write a path, file:// or package://")));
    }
    let path = Path::new(filename);
    let full = if path.is_absolute() { path.to_path_buf() } else { folder.ok_or_else(no_folder)?.join(path) };
    existing(full).map_err(not_found)
}

/// `path` when it is a file, else why not.
fn existing(path: PathBuf) -> std::result::Result<PathBuf, String> {
    if path.is_file() {
        Ok(path)
    } else {
        Err(looked_for(&[path]))
    }
}

/// "not found; looked for A, B and N more".
fn looked_for(tried: &[PathBuf]) -> String {
    let shown: Vec<String> = tried.iter().take(LISTED).map(|p| p.display().to_string()).collect();
    let more = tried.len().saturating_sub(LISTED);
    let more = if more > 0 { format!(" and {more} more") } else { String::new() };
    format!("no such file (looked for {}{more})", shown.join(", "))
}

/// The bounding box `[min, max]` of the vertices of the mesh file at `path` (in the mesh's
/// own units and frame, unscaled), by the rules of the module documentation.
///
/// # Errors
/// [`Error::Io`] for a file that cannot be read or is not a regular file,
/// [`Error::TooLarge`] above [`MAX_MESH_BYTES`], [`Error::Parse`] naming the file (and the
/// line in a text format) for another format, a truncated or malformed file, a non-finite
/// vertex or no vertex at all.
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let obj = dir.path().join("wedge.obj");
/// std::fs::write(&obj, "# a wedge\nv 0 0 0\nv 0.2 0 0\nv 0 0.1 0.05\nf 1 2 3\n").unwrap();
/// assert_eq!(denoc::model::mesh::read_bounds(&obj).unwrap(), [[0.0, 0.0, 0.0], [0.2, 0.1, 0.05]]);
/// ```
pub fn read_bounds(path: &Path) -> Result<[[f64; 3]; 2]> {
    read_bounds_limited(path, MAX_MESH_BYTES)
}

/// [`read_bounds`] with another size limit (the tests' small one).
fn read_bounds_limited(path: &Path, limit: u64) -> Result<[[f64; 3]; 2]> {
    let io = |source: std::io::Error| Error::Io { path: path.to_path_buf(), source };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(io(std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a regular file")));
    }
    let too_large = |size: u64| Error::TooLarge {
        what: format!("mesh file {}", path.display()),
        size,
        limit,
        unit: "bytes",
        hint: None,
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let parse = |line: Option<usize>, message: String| Error::Parse { file: path.display().to_string(), line, message };
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let format = match ext.as_str() {
        "stl" => Format::Stl,
        "obj" => Format::Obj,
        other => {
            let found = if other.is_empty() { "a file without extension".into() } else { format!("'.{other}'") };
            return Err(parse(None, format!("{found} is not a mesh format denoc reads (STL, OBJ)")));
        }
    };
    let mut bytes = Vec::new();
    // the file may have grown since its size was read: never more than the limit
    std::fs::File::open(path).and_then(|f| f.take(limit + 1).read_to_end(&mut bytes)).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    bounds_of(&bytes, format).map_err(|(line, message)| parse(line, message))
}

/// A mesh file format.
#[derive(Clone, Copy, Debug)]
enum Format {
    Stl,
    Obj,
}

/// Why a file's bytes are refused: the line (text formats) and the message.
type Refusal = (Option<usize>, String);

/// The bounding box of the vertices of a file's bytes.
fn bounds_of(bytes: &[u8], format: Format) -> std::result::Result<[[f64; 3]; 2], Refusal> {
    let mut b = Bounds::default();
    match format {
        Format::Stl => stl(bytes, &mut b)?,
        Format::Obj => text_vertices(bytes, "v", &mut b)?,
    }
    b.done(match format {
        Format::Stl => "an STL lists its vertices as 'vertex X Y Z' (ASCII) or in triangles (binary)",
        Format::Obj => "an OBJ lists its vertices as 'v X Y Z'",
    })
}

/// The smallest and largest coordinates seen.
struct Bounds {
    lo: [f64; 3],
    hi: [f64; 3],
    count: u64,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds { lo: [f64::INFINITY; 3], hi: [f64::NEG_INFINITY; 3], count: 0 }
    }
}

impl Bounds {
    fn add(&mut self, v: [f64; 3]) -> std::result::Result<(), String> {
        if !v.iter().all(|x| x.is_finite()) {
            return Err(format!("the vertex {v:?} is not finite"));
        }
        for i in 0..3 {
            self.lo[i] = self.lo[i].min(v[i]);
            self.hi[i] = self.hi[i].max(v[i]);
        }
        self.count += 1;
        Ok(())
    }
    fn done(self, hint: &str) -> std::result::Result<[[f64; 3]; 2], Refusal> {
        if self.count == 0 {
            return Err((None, format!("no vertex found: {hint}")));
        }
        Ok([self.lo, self.hi])
    }
}

/// An STL's vertices: binary when the size fits the header's triangle count, else ASCII
/// when it starts with `solid`, else a binary file that is refused as truncated.
fn stl(bytes: &[u8], b: &mut Bounds) -> std::result::Result<(), Refusal> {
    let count = bytes.get(80..84).and_then(|h| <[u8; 4]>::try_from(h).ok()).map(|h| u64::from(u32::from_le_bytes(h)));
    let binary_size = count.map(|c| 84 + 50 * c);
    let len = bytes.len() as u64;
    let starts_solid = {
        let start = bytes.iter().position(|c| !c.is_ascii_whitespace()).unwrap_or(bytes.len());
        bytes.get(start..start + 5).is_some_and(|w| w.eq_ignore_ascii_case(b"solid"))
    };
    match (count, binary_size) {
        (Some(c), Some(size)) if size == len || (size < len && !starts_solid) => binary_stl(bytes, c, b),
        _ if starts_solid => text_vertices(bytes, "vertex", b),
        (None, _) => Err((None, format!("truncated: {len} bytes, shorter than the 84-byte header of a binary STL"))),
        (Some(c), Some(size)) => Err((
            None,
            format!(
                "truncated: the binary STL header announces {c} triangles ({size} bytes), the file has {len} bytes"
            ),
        )),
        (Some(_), None) => Err((None, "not an STL".into())),
    }
}

/// The vertices of a binary STL of `count` triangles (50 bytes each after the 84-byte
/// header: a normal, three vertices of three little-endian f32, two attribute bytes).
fn binary_stl(bytes: &[u8], count: u64, b: &mut Bounds) -> std::result::Result<(), Refusal> {
    let f32_at = |at: usize| bytes.get(at..at + 4).and_then(|x| <[u8; 4]>::try_from(x).ok()).map(f32::from_le_bytes);
    for t in 0..count as usize {
        for v in 0..3 {
            let at = 84 + 50 * t + 12 + 12 * v;
            let xyz = [f32_at(at), f32_at(at + 4), f32_at(at + 8)];
            let [Some(x), Some(y), Some(z)] = xyz else {
                return Err((None, format!("truncated in triangle {}", t + 1)));
            };
            b.add([f64::from(x), f64::from(y), f64::from(z)])
                .map_err(|m| (None, format!("triangle {}: {m}", t + 1)))?;
        }
    }
    Ok(())
}

/// The vertices of a text format: every line whose first word is `keyword` (any case)
/// followed by three numbers (more are ignored: an OBJ's w or colours).
fn text_vertices(bytes: &[u8], keyword: &str, b: &mut Bounds) -> std::result::Result<(), Refusal> {
    let text = String::from_utf8_lossy(bytes);
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if !words.next().is_some_and(|w| w.eq_ignore_ascii_case(keyword)) {
            continue;
        }
        let mut xyz = [0.0; 3];
        for x in &mut xyz {
            *x = words.next().and_then(|w| w.parse::<f64>().ok()).ok_or_else(|| {
                (Some(i + 1), format!("'{keyword}' needs three numbers: '{}'", crate::text::truncated(line.trim(), 80)))
            })?;
        }
        b.add(xyz).map_err(|m| (Some(i + 1), m))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A binary STL of these triangles (header starting with `header`).
    fn binary(header: &[u8], triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut out = vec![b' '; 80];
        out[..header.len()].copy_from_slice(header);
        out.extend((triangles.len() as u32).to_le_bytes());
        for t in triangles {
            out.extend([0u8; 12]);
            for v in t {
                for x in v {
                    out.extend(x.to_le_bytes());
                }
            }
            out.extend([0u8; 2]);
        }
        out
    }

    const TWO: [[[f32; 3]; 3]; 2] =
        [[[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.25, 0.0]], [[0.0, 0.0, -0.125], [0.5, 0.25, 0.0], [0.0, 0.0, 1.0]]];

    #[test]
    fn a_binary_stl_gives_its_box_even_when_its_header_says_solid() {
        for header in [&b"binary"[..], b"solid but binary"] {
            let b = bounds_of(&binary(header, &TWO), Format::Stl).unwrap();
            assert_eq!(b, [[0.0, 0.0, -0.125], [0.5, 0.25, 1.0]]);
        }
    }

    #[test]
    fn ascii_stl_and_obj_give_their_boxes() {
        let stl = "solid s\n facet normal 0 0 1\n  outer loop\n   VERTEX 1 2 3\n   vertex -1 0 2.5\n   vertex 0 \
                   4 3\n  endloop\n endfacet\nendsolid s\n";
        assert_eq!(bounds_of(stl.as_bytes(), Format::Stl).unwrap(), [[-1.0, 0.0, 2.5], [1.0, 4.0, 3.0]]);
        let obj = "# cube corner\nvn 0 0 1\nvt 0.5 0.5\nv 1 1 1 1.0\nv -1 -2 -3 0.1 0.2 0.3\nf 1 2 1\n";
        assert_eq!(bounds_of(obj.as_bytes(), Format::Obj).unwrap(), [[-1.0, -2.0, -3.0], [1.0, 1.0, 1.0]]);
    }

    #[test]
    fn malformed_files_are_refused_with_a_reason() {
        let refused = |bytes: &[u8], format, words: &str| {
            let (_, message) = bounds_of(bytes, format).unwrap_err();
            assert!(message.contains(words), "{message}");
        };
        refused(b"", Format::Stl, "truncated");
        refused(&binary(b"x", &[]), Format::Stl, "no vertex");
        let mut nan = TWO;
        nan[1][2][1] = f32::NAN;
        refused(&binary(b"x", &nan), Format::Stl, "triangle 2");
        refused(b"solid x\nvertex 1 2\n", Format::Stl, "three numbers");
        refused(b"v 1 inf 2\n", Format::Obj, "not finite");
        refused(b"# nothing\nf 1 2 3\n", Format::Obj, "no vertex");
        assert_eq!(bounds_of(b"v 1 x 2\n", Format::Obj).unwrap_err().0, Some(1));
    }

    #[test]
    fn every_truncation_of_a_mesh_is_refused_or_read_without_panic() {
        let full = binary(b"x", &TWO);
        for n in 0..full.len() {
            assert!(bounds_of(&full[..n], Format::Stl).is_err(), "binary cut at {n}");
        }
        let ascii = b"solid s\nfacet normal 0 0 1\nouter loop\nvertex 1 2 3\nvertex 4 5 6\nvertex 7 8 9\nendloop\n";
        let obj = b"v 1 2 3\nv 4 5 6\nf 1 2 2\n";
        for (bytes, format) in [(&ascii[..], Format::Stl), (&obj[..], Format::Obj)] {
            for n in 0..bytes.len() {
                // a cut inside a number may still read as numbers: only no panic, and a box when read
                if let Ok([lo, hi]) = bounds_of(&bytes[..n], format) {
                    assert!((0..3).all(|i| lo[i] <= hi[i]));
                }
            }
        }
    }

    #[test]
    fn garbage_bytes_do_not_panic() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(10);
        for round in 0..400 {
            let len = rng.gen_range(0..600);
            let mut bytes: Vec<u8> = (0..len).map(|_| rng.gen()).collect();
            if round % 3 == 0 && bytes.len() > 5 {
                bytes[..5].copy_from_slice(b"solid");
            }
            if round % 5 == 0 && bytes.len() > 84 {
                // a header announcing a huge or a fitting triangle count
                let count: u32 = if round % 2 == 0 { u32::MAX } else { ((bytes.len() - 84) / 50) as u32 };
                bytes[80..84].copy_from_slice(&count.to_le_bytes());
            }
            for format in [Format::Stl, Format::Obj] {
                if let Ok([lo, hi]) = bounds_of(&bytes, format) {
                    assert!((0..3).all(|i| lo[i] <= hi[i] && lo[i].is_finite() && hi[i].is_finite()));
                }
            }
        }
    }

    #[test]
    fn files_are_read_within_the_size_limit_and_by_their_extension() {
        let dir = tempfile::tempdir().unwrap();
        let stl = dir.path().join("part.STL");
        std::fs::write(&stl, binary(b"x", &TWO)).unwrap();
        assert_eq!(read_bounds(&stl).unwrap()[1], [0.5, 0.25, 1.0]);
        assert!(matches!(read_bounds_limited(&stl, 100), Err(Error::TooLarge { size: 184, limit: 100, .. })));
        let dae = dir.path().join("part.dae");
        std::fs::write(&dae, "<COLLADA/>").unwrap();
        let message = read_bounds(&dae).unwrap_err().to_string();
        assert!(message.contains("'.dae'") && message.contains("STL, OBJ"), "{message}");
        assert!(matches!(read_bounds(dir.path()), Err(Error::Io { .. })));
        assert!(matches!(read_bounds(&dir.path().join("missing.stl")), Err(Error::Io { .. })));
    }

    #[test]
    fn meshes_are_found_from_the_model_folder() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        for f in ["pkg/meshes/a.stl", "pkg/urdf/local.stl", "robots/pkg2/meshes/b.stl", "abs.stl"] {
            std::fs::create_dir_all(root.join(f).parent().unwrap()).unwrap();
            std::fs::write(root.join(f), b"").unwrap();
        }
        let urdf = root.join("pkg/urdf/arm.urdf");
        let source = urdf.to_str().unwrap();
        let found = |name: &str| resolve(name, source).map(|p| p.canonicalize().unwrap());
        let at = |f: &str| root.join(f).canonicalize().unwrap();
        assert_eq!(found("local.stl").unwrap(), at("pkg/urdf/local.stl"));
        assert_eq!(found("../meshes/a.stl").unwrap(), at("pkg/meshes/a.stl"));
        assert_eq!(found("package://pkg/meshes/a.stl").unwrap(), at("pkg/meshes/a.stl"));
        // a package found as a folder of that name next to an ancestor of the model's folder
        let deep = root.join("robots/pkg2/urdf/x/arm.urdf");
        let found_deep = resolve("package://pkg2/meshes/b.stl", deep.to_str().unwrap()).unwrap();
        assert_eq!(found_deep.canonicalize().unwrap(), at("robots/pkg2/meshes/b.stl"));
        let abs = at("abs.stl");
        assert_eq!(found(abs.to_str().unwrap()).unwrap(), abs);
        assert_eq!(found(&format!("file://{}", abs.display())).unwrap(), abs);
        let missing = found("package://pkg/meshes/none.stl").unwrap_err().to_string();
        assert!(missing.contains("looked for") && missing.contains("more"), "{missing}");
        assert!(found("http://example.com/a.stl").unwrap_err().to_string().contains("'http://' is not read"));
        assert!(found("package://pkg").is_err() && found("package:///a.stl").is_err());
        assert!(resolve("a.stl", "bundled:ur5").unwrap_err().to_string().contains("bundled"));
    }
}
