//! The encodings vendor tools write model descriptions in.

use super::DescriptionError;

/// A Windows-1252 byte: Latin-1 but for 0x80–0x9F, which hold punctuation and letters
/// (the five bytes the code page leaves undefined keep their Latin-1 meaning).
fn windows_1252(b: u8) -> char {
    const HIGH: [char; 32] = [
        '€', '\u{81}', '‚', 'ƒ', '„', '…', '†', '‡', 'ˆ', '‰', 'Š', '‹', 'Œ', '\u{8d}', 'Ž',
        '\u{8f}', '\u{90}', '‘', '’', '“', '”', '•', '–', '—', '˜', '™', 'š', '›', 'œ', '\u{9d}',
        'ž', 'Ÿ',
    ];
    match b {
        0x80..=0x9f => HIGH[usize::from(b - 0x80)],
        _ => char::from(b),
    }
}

/// The text of a model description file, as vendor tools write them: UTF-8 (with or
/// without a byte-order mark), or the bytes mapped one to one onto
/// characters when the declaration names ISO-8859-1 (Latin-1) or Windows-1252.
pub fn decode(bytes: &[u8]) -> Result<String, DescriptionError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(200)]).to_lowercase();
    let declared = head
        .strip_prefix("<?xml")
        .and_then(|h| h.split("?>").next())
        .and_then(|decl| decl.split("encoding").nth(1))
        .map(|rest| {
            rest.trim_start_matches([' ', '='])
                .trim_start_matches(['"', '\''])
                .split(['"', '\''])
                .next()
                .unwrap_or_default()
                .trim()
                .to_string()
        });
    match declared.as_deref() {
        Some("iso-8859-1" | "latin1" | "latin-1" | "iso_8859-1") => {
            Ok(bytes.iter().map(|&b| char::from(b)).collect())
        }
        Some("windows-1252" | "cp1252") => Ok(bytes.iter().map(|&b| windows_1252(b)).collect()),
        Some(e) if !e.is_empty() && e != "utf-8" && e != "utf8" && e != "us-ascii" => {
            Err(DescriptionError(format!(
                "the file is declared in encoding `{e}`; gdmi reads UTF-8, ISO-8859-1 and Windows-1252"
            )))
        }
        _ => String::from_utf8(bytes.to_vec()).map_err(|e| {
            DescriptionError(format!(
                "the file is not valid UTF-8 (at byte {}) and its declaration names no other encoding",
                e.utf8_error().valid_up_to()
            ))
        }),
    }
}
