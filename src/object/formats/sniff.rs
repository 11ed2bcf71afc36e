//! What an upload's bytes are, from the bytes: so a file sent with the wrong `format`
//! is told so by name ("this looks like an OBJ file"), and `format` may be left out.
//!
//! Each test is one that a file of another format cannot pass by accident, so a file
//! is never refused for its content matching the wrong rule; what no rule recognises is
//! `None`, and then the declared format decides alone.
//!
//! - GLB: the `glTF` magic. PLY: a first line `ply`. A zip archive: `PK\x03\x04`.
//! - Binary STL: 84 bytes of header and count, then exactly 50 bytes a triangle.
//! - ASCII STL: text opening with `solid`.
//! - XML: a `<COLLADA` element is COLLADA, a `<robot` element a URDF.
//! - glTF JSON: text opening with `{`.
//! - OBJ: text whose first line that is not blank or a `#` comment opens with an OBJ
//!   statement (`v`, `vt`, `vn`, `f`, `o`, `g`, `s`, `l`, `p`, `mtllib`, `usemtl`).

use super::name::MeshFormat;

/// What the bytes look like.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sniffed {
    /// A mesh file graspd reads.
    Mesh(MeshFormat),
    /// A URDF robot description (uploaded as a multipart bundle with `format=urdf`).
    Urdf,
    /// A zip archive (not read: a bundle is sent as multipart/form-data).
    Zip,
}

impl Sniffed {
    /// How an answer names it.
    pub fn describe(self) -> &'static str {
        match self {
            Sniffed::Mesh(MeshFormat::Stl) => "an STL file",
            Sniffed::Mesh(MeshFormat::Obj) => "an OBJ file",
            Sniffed::Mesh(MeshFormat::Ply) => "a PLY file",
            Sniffed::Mesh(MeshFormat::Dae) => "a COLLADA (.dae) file",
            Sniffed::Mesh(MeshFormat::Gltf) => "a glTF JSON (.gltf) file",
            Sniffed::Mesh(MeshFormat::Glb) => "a binary glTF (.glb) file",
            Sniffed::Urdf => "a URDF",
            Sniffed::Zip => "a zip archive",
        }
    }

    /// What to send instead.
    pub fn fix(self) -> String {
        match self {
            Sniffed::Mesh(f) => format!(
                "send format={0} or leave format out (a file: name it .{0})",
                f.as_str()
            ),
            Sniffed::Urdf => {
                "send it with its mesh files as multipart/form-data with format=urdf".to_owned()
            }
            Sniffed::Zip => "unpack it and send the files as multipart/form-data, each part \
                             named by its path (format=urdf or format=gltf)"
                .to_owned(),
        }
    }
}

/// How many leading bytes the text tests look at.
const HEAD: usize = 4096;

/// What `bytes` look like, when a rule recognises them.
pub fn sniff(bytes: &[u8]) -> Option<Sniffed> {
    if bytes.starts_with(b"glTF") {
        return Some(Sniffed::Mesh(MeshFormat::Glb));
    }
    if bytes.starts_with(b"PK\x03\x04") {
        return Some(Sniffed::Zip);
    }
    if bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n") {
        return Some(Sniffed::Mesh(MeshFormat::Ply));
    }
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        if 84 + 50 * count == bytes.len() as u64 {
            return Some(Sniffed::Mesh(MeshFormat::Stl));
        }
    }
    let head = &bytes[..bytes.len().min(HEAD)];
    if head.contains(&0) {
        return None;
    }
    let text = String::from_utf8_lossy(head);
    let text = text.trim_start_matches('\u{feff}').trim_start();
    if text
        .get(..5)
        .is_some_and(|s| s.eq_ignore_ascii_case("solid"))
    {
        return Some(Sniffed::Mesh(MeshFormat::Stl));
    }
    if text.starts_with('<') {
        return if text.contains("<COLLADA") {
            Some(Sniffed::Mesh(MeshFormat::Dae))
        } else if text.contains("<robot") {
            Some(Sniffed::Urdf)
        } else {
            None
        };
    }
    if text.starts_with('{') {
        return Some(Sniffed::Mesh(MeshFormat::Gltf));
    }
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))?;
    let keyword = first.split_whitespace().next()?;
    const OBJ: [&str; 11] = [
        "v", "vt", "vn", "f", "o", "g", "s", "l", "p", "mtllib", "usemtl",
    ];
    (OBJ.contains(&keyword) && first.len() > keyword.len())
        .then_some(Sniffed::Mesh(MeshFormat::Obj))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary_stl(triangles: u32) -> Vec<u8> {
        let mut b = b"solid but binary: the header may say anything".to_vec();
        b.resize(80, b' ');
        b.extend(triangles.to_le_bytes());
        b.resize(84 + 50 * triangles as usize, 0);
        b
    }

    #[test]
    fn each_format_is_told_by_its_content() {
        let cases: [(&[u8], Option<Sniffed>); 11] = [
            (b"glTF\x02\0\0\0", Some(Sniffed::Mesh(MeshFormat::Glb))),
            (
                b"ply\nformat ascii 1.0\n",
                Some(Sniffed::Mesh(MeshFormat::Ply)),
            ),
            (b"PK\x03\x04rest", Some(Sniffed::Zip)),
            (
                b"  solid cube\n facet normal 0 0 1\n",
                Some(Sniffed::Mesh(MeshFormat::Stl)),
            ),
            (
                b"<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"x\">",
                Some(Sniffed::Mesh(MeshFormat::Dae)),
            ),
            (
                b"<?xml version=\"1.0\"?>\n<robot name=\"r\">",
                Some(Sniffed::Urdf),
            ),
            (
                b"{\"asset\": {\"version\": \"2.0\"}}",
                Some(Sniffed::Mesh(MeshFormat::Gltf)),
            ),
            (
                b"# Blender\nmtllib a.mtl\no Cube\nv 1 1 1\n",
                Some(Sniffed::Mesh(MeshFormat::Obj)),
            ),
            (
                b"\xef\xbb\xbfv 0 0 0\nv 1 0 0\n",
                Some(Sniffed::Mesh(MeshFormat::Obj)),
            ),
            (b"hello world\n", None),
            (b"<html></html>", None),
        ];
        for (bytes, want) in cases {
            assert_eq!(sniff(bytes), want, "{:?}", String::from_utf8_lossy(bytes));
        }
        assert_eq!(sniff(&binary_stl(3)), Some(Sniffed::Mesh(MeshFormat::Stl)));
        // One byte off the announced size: not recognisably anything (the STL parser
        // then says it is truncated).
        let mut cut = binary_stl(3);
        cut.pop();
        assert_eq!(sniff(&cut), None);
    }
}
