//! serde's messages in plain words: what a client reads in a problem's `detail` must
//! not be Rust (`expected f64`, `struct HandSpec`, `Some(..)`) or parser jargon (`EOF
//! while parsing a value`). Every malformed-request message goes through [`plain`];
//! a message graspd wrote itself matches none of serde's shapes and is left as it is.

/// `message` (from serde_json, serde_norway or serde itself) in plain words.
pub fn plain(message: &str) -> String {
    let (body, place) = split_place(message);
    let said = if body.starts_with("EOF while parsing") {
        match place {
            Some((1, 0)) | None if body.ends_with("a value") => {
                return "the body is empty: send a JSON object".to_owned();
            }
            _ => "the document ends too early: a closing quote, bracket or brace is missing"
                .to_owned(),
        }
    } else if body == "expected value" {
        "not JSON here: expected a value (a number, a string, an object, an array, true, false or null)"
            .to_owned()
    } else if let Some(rest) = body
        .strip_prefix("invalid type: ")
        .or_else(|| body.strip_prefix("invalid value: "))
    {
        match rest.rsplit_once(", expected ") {
            Some((got, want)) => format!("expected {}, got {}", expected(want), found(got)),
            None => body.to_owned(),
        }
    } else if let Some(name) = body.strip_prefix("data did not match any variant of untagged enum ")
    {
        format!("expected {}", untagged(name.trim()))
    } else {
        swap_types(body)
    };
    match place {
        Some((line, column)) => format!("{said} (line {line}, column {column})"),
        None => said,
    }
}

/// The message and the place serde_json or YAML appended (` at line L column C`).
fn split_place(message: &str) -> (&str, Option<(u64, u64)>) {
    let Some((body, at)) = message.rsplit_once(" at line ") else {
        return (message, None);
    };
    let mut parts = at.split(" column ");
    let line = parts.next().and_then(|l| l.trim().parse().ok());
    let column = parts
        .next()
        .and_then(|c| c.split(|ch: char| !ch.is_ascii_digit()).next())
        .and_then(|c| c.parse().ok());
    match (line, column) {
        (Some(l), Some(c)) => (body, Some((l, c))),
        _ => (message, None),
    }
}

/// serde's name of what it expected, as a person would say it.
fn expected(want: &str) -> String {
    let want = want.trim();
    match want {
        "f64" | "f32" => "a number".to_owned(),
        "u8" | "u16" | "u32" | "u64" | "u128" | "usize" => "a whole number, 0 or more".to_owned(),
        "i8" | "i16" | "i32" | "i64" | "i128" | "isize" => "a whole number".to_owned(),
        "a sequence" | "sequence" => "an array".to_owned(),
        "a map" | "map" => "an object".to_owned(),
        "unit" => "null".to_owned(),
        "char" => "a single character".to_owned(),
        "a borrowed string" => "a string".to_owned(),
        "struct HandSpec" => "a hand: a string id, {\"gripper\": id} or an object".to_owned(),
        "struct QualitySpec" => "quality settings: true, false or an object".to_owned(),
        _ => {
            if let Some(rest) = want.strip_prefix("a tuple of size ") {
                format!("an array of {rest}")
            } else if want.starts_with("tuple struct ") {
                "an array".to_owned()
            } else if want.starts_with("struct ") {
                "an object".to_owned()
            } else if want.starts_with("enum ") || want == "variant identifier" {
                "one of the names the field accepts".to_owned()
            } else {
                want.to_owned()
            }
        }
    }
}

/// serde's description of what it found (`string "x"`, `integer `3``).
fn found(got: &str) -> String {
    let got = got.trim();
    let ticked = |s: &str| s.trim_matches('`').to_owned();
    if let Some(s) = got.strip_prefix("string ") {
        format!("the string {s}")
    } else if let Some(n) = got
        .strip_prefix("integer ")
        .or_else(|| got.strip_prefix("floating point "))
    {
        format!("the number {}", ticked(n))
    } else if let Some(b) = got.strip_prefix("boolean ") {
        ticked(b)
    } else {
        match got {
            "map" => "an object".to_owned(),
            "sequence" => "an array".to_owned(),
            "unit value" | "null" | "unit" => "null".to_owned(),
            "Option value" => "a value".to_owned(),
            other => other.to_owned(),
        }
    }
}

/// What an untagged enum of the wire accepts.
fn untagged(name: &str) -> String {
    match name {
        "PadNormal" => "\"radial\" or a vector [x, y, z]".to_owned(),
        _ => "one of the forms this field accepts (openapi.yaml lists them)".to_owned(),
    }
}

/// Rust type names inside other messages (`invalid length 2, expected f64`...).
fn swap_types(body: &str) -> String {
    match body.rsplit_once(", expected ") {
        Some((head, want)) if head.starts_with("invalid length ") => {
            format!("{head}, expected {}", expected(want))
        }
        _ => body.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::plain;

    #[test]
    fn serde_shapes_become_plain_words() {
        for (from, to) in [
            (
                "EOF while parsing a value at line 1 column 0",
                "the body is empty: send a JSON object",
            ),
            (
                "EOF while parsing an object at line 3 column 1",
                "the document ends too early: a closing quote, bracket or brace is missing (line 3, column 1)",
            ),
            (
                "invalid type: string \"x\", expected f64 at line 1 column 12",
                "expected a number, got the string \"x\" (line 1, column 12)",
            ),
            (
                "invalid type: string \"builtin:robotiq-2f-85\", expected struct HandSpec",
                "expected a hand: a string id, {\"gripper\": id} or an object, got the string \"builtin:robotiq-2f-85\"",
            ),
            (
                "invalid value: integer `-1`, expected usize",
                "expected a whole number, 0 or more, got the number -1",
            ),
            (
                "invalid type: map, expected a sequence",
                "expected an array, got an object",
            ),
            (
                "invalid type: boolean `true`, expected struct QualitySpec",
                "expected quality settings: true, false or an object, got true",
            ),
            (
                "data did not match any variant of untagged enum PadNormal",
                "expected \"radial\" or a vector [x, y, z]",
            ),
            (
                "expected value at line 1 column 1",
                "not JSON here: expected a value (a number, a string, an object, an array, true, false or null) (line 1, column 1)",
            ),
            ("missing field `object`", "missing field `object`"),
            ("must be in (0, 180] degrees", "must be in (0, 180] degrees"),
        ] {
            assert_eq!(plain(from), to, "{from}");
        }
    }

    #[test]
    fn no_rust_type_name_survives() {
        for from in [
            "invalid type: string \"a\", expected u64",
            "invalid type: null, expected i32",
            "invalid type: sequence, expected struct Load",
            "invalid length 2, expected a tuple of size 3",
            "invalid type: floating point `1.5`, expected usize",
        ] {
            let said = plain(from);
            for token in [
                "f64", "u64", "i32", "usize", "struct", "tuple", "Some(", "EOF",
            ] {
                assert!(!said.contains(token), "{from} -> {said}");
            }
        }
    }
}
