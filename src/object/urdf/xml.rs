//! A lenient pre-read of URDF text with `roxmltree`, before `urdf-rs` sees it:
//! what urdf-rs cannot parse but a URDF may legally carry (pybullet's `<cdf>`
//! geometry, vendor geometry extensions, a `<?xml version="0.0"?>` declaration)
//! is blanked out with a warning, so the rest of the file still loads. Blanking
//! keeps every byte offset and line, so later positions stay right.

use crate::object::error::{LoadError, LoadErrorKind};
use std::collections::BTreeSet;

/// Geometry elements graspd meshes.
const GEOMETRIES: &[&str] = &["box", "cylinder", "capsule", "sphere", "mesh"];
/// Link children graspd reads; others (pybullet's `<contact>`, ...) are ignored.
const LINK_CHILDREN: &[&str] = &["inertial", "visual", "collision"];
/// Robot children urdf-rs understands or that are common and harmless.
const ROBOT_CHILDREN: &[&str] = &["link", "joint", "material", "transmission", "gazebo"];

/// The text to give urdf-rs and the warnings for what was left out.
pub fn sanitize(text: &str) -> Result<(String, Vec<String>), LoadError> {
    let mut out = text.as_bytes().to_vec();
    let mut warnings = Vec::new();
    // roxmltree accepts only XML 1.x declarations; pybullet writes version="0.0".
    if let Some(decl_end) = declaration_end(text) {
        blank(&mut out, 0..decl_end);
    }
    let cleaned = String::from_utf8(out.clone())
        .map_err(|_| LoadError::new(LoadErrorKind::Xml, "the URDF is not UTF-8 text"))?;
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(&cleaned, opts).map_err(|e| {
        let p = e.pos();
        LoadError::new(LoadErrorKind::Xml, format!("XML: {e}"))
            .at(format!("line {}, column {}", p.row, p.col))
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(LoadError::new(
            LoadErrorKind::Xml,
            format!(
                "the root element is <{}>; a URDF's is <robot>",
                root.tag_name().name()
            ),
        ));
    }
    let line = |n: roxmltree::Node| doc.text_pos_at(n.range().start).row;
    let mut ignored: BTreeSet<String> = BTreeSet::new();
    for child in root.children().filter(|n| n.is_element()) {
        let tag = child.tag_name().name();
        if !ROBOT_CHILDREN.contains(&tag) {
            ignored.insert(format!("<{tag}>"));
        }
        if tag != "link" {
            continue;
        }
        let link = child.attribute("name").unwrap_or("?");
        let mut count = [0usize; 2];
        for el in child.children().filter(|n| n.is_element()) {
            let what = el.tag_name().name();
            let slot = match what {
                "visual" => 0,
                "collision" => 1,
                w if !LINK_CHILDREN.contains(&w) => {
                    ignored.insert(format!("<{w}>"));
                    continue;
                }
                _ => continue,
            };
            count[slot] += 1;
            let at = format!("link {link:?} {what} {} (line {})", count[slot], line(el));
            let shape = el
                .children()
                .find(|n| n.has_tag_name("geometry"))
                .and_then(|g| g.children().find(|n| n.is_element()));
            let skip = match shape {
                None => Some(format!("{at} has no geometry and was skipped")),
                Some(s) if !GEOMETRIES.contains(&s.tag_name().name()) => Some(format!(
                    "{at}: <{}> geometry is not supported (graspd reads box, cylinder, \
                     capsule, sphere and mesh) and was skipped",
                    s.tag_name().name()
                )),
                _ => None,
            };
            if let Some(w) = skip {
                blank(&mut out, el.range());
                warnings.push(w);
            }
        }
    }
    if !ignored.is_empty() {
        warnings.push(format!(
            "elements graspd does not use were ignored: {}",
            ignored.into_iter().collect::<Vec<_>>().join(", ")
        ));
    }
    let text = String::from_utf8(out)
        .map_err(|_| LoadError::new(LoadErrorKind::Xml, "the URDF is not UTF-8 text"))?;
    Ok((text, warnings))
}

/// The byte just past a leading `<?xml ...?>` declaration, if there is one.
fn declaration_end(text: &str) -> Option<usize> {
    let start = text.len() - text.trim_start_matches('\u{feff}').trim_start().len();
    let rest = &text[start..];
    rest.starts_with("<?xml")
        .then(|| rest.find("?>").map(|e| start + e + 2))
        .flatten()
}

/// Overwrites a byte range with spaces, keeping newlines (and so every line number).
/// The range always spans whole elements, so no UTF-8 sequence is cut.
fn blank(bytes: &mut [u8], range: std::ops::Range<usize>) {
    for b in &mut bytes[range] {
        if *b != b'\n' && *b != b'\r' {
            *b = b' ';
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdf_collision_is_blanked_with_a_warning() {
        let t = r#"<?xml version="0.0" ?>
<robot name="r"><link name="a"><contact/><collision><geometry><cdf filename="x.cdf"/></geometry></collision>
<visual><geometry><box size="1 1 1"/></geometry></visual></link></robot>"#;
        let (out, w) = sanitize(t).unwrap();
        assert_eq!(out.len(), t.len());
        assert!(!out.contains("cdf") && out.contains("<box"));
        assert!(w[0].contains("<cdf> geometry is not supported"), "{w:?}");
        assert!(w[0].contains("line 2"), "{w:?}");
        assert!(w[1].contains("<contact>"), "{w:?}");
    }

    #[test]
    fn malformed_xml_names_the_position() {
        let e = sanitize("<robot>\n<link name=\"a\">\n</robot>").unwrap_err();
        assert_eq!(e.kind, LoadErrorKind::Xml);
        assert!(e.location.unwrap().starts_with("line 3"));
    }
}
