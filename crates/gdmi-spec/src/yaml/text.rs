//! The checks on a YAML text before any parser sees it: its size, its nesting, the
//! characters YAML forbids; and the escaping of user text quoted in messages.

use super::Place;
use std::path::Path;

/// The largest YAML text gdmi reads (a spec, a symptom file): refused before parsing.
pub const MAX_BYTES: usize = 4 << 20;
/// The deepest nesting of mappings and sequences gdmi reads (a spec nests five deep).
pub const MAX_DEPTH: usize = 32;

/// The text of the YAML file at `path` (`what` it holds: "spec"), refused past [`MAX_BYTES`] before it is read (a
/// FIFO or a device is read up to the limit, never without end), and refused when it is
/// not UTF-8 with the place of the first bad byte.
pub fn read_file(path: &Path, what: &str) -> Result<String, (Option<(usize, usize)>, String)> {
    use std::io::Read;
    let unreadable = |e: std::io::Error| (None, format!("cannot read the {what}: {e}"));
    let file = std::fs::File::open(path).map_err(unreadable)?;
    let mut bytes = Vec::new();
    file.take(MAX_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(unreadable)?;
    if bytes.len() > MAX_BYTES {
        return Err((
            None,
            format!(
                "the file is more than {} bytes, the limit for a YAML file (docs/limits.md)",
                crate::limits::grouped(MAX_BYTES as u64)
            ),
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let good = &e.as_bytes()[..at];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        let col = good.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        (
            Some((line, col)),
            format!("the file is not UTF-8 text (byte {at} is not part of a character)"),
        )
    })
}

/// Whether `text` passes [`read`]'s first checks (size, nesting, characters): a text
/// that does not is never given to a parser.
pub fn readable(text: &str) -> bool {
    precheck(text).is_none()
}

/// What [`precheck`] refuses, and where.
pub(super) struct Refused {
    pub(super) at: Option<Place>,
    pub(super) message: String,
}

/// Refuses, in one linear pass before any parser sees it, a text that is too large, nests
/// too deep, or holds a character YAML forbids (with the character escaped, so that a
/// terminal escape code is shown, not obeyed). The parsers take seconds to minutes on
/// 100 KB of nesting before they give up; this takes microseconds.
pub(super) fn precheck(text: &str) -> Option<Refused> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.len() > MAX_BYTES {
        return Some(Refused {
            at: None,
            message: format!(
                "the file is {} bytes, more than the limit of {} for a YAML file (docs/limits.md)",
                crate::limits::grouped(text.len() as u64),
                crate::limits::grouped(MAX_BYTES as u64)
            ),
        });
    }
    // Block nesting: the indentation of the open lines; flow nesting: open brackets.
    let mut indents: Vec<usize> = vec![];
    let mut flow = 0usize;
    for (l, line) in text.split('\n').enumerate() {
        let line = line.strip_suffix('\r').unwrap_or(line);
        if let Some((c, ch)) = line.char_indices().find(|&(_, ch)| forbidden(ch)) {
            let col = line[..c].chars().count() + 1;
            return Some(Refused {
                at: Some((l + 1, col)),
                message: format!(
                    "the character {} is not allowed in YAML text (write it as an escape inside double quotes if it is meant)",
                    printable(&ch.to_string())
                ),
            });
        }
        let body = line.trim_start_matches(' ');
        let indent = line.len() - body.len();
        if flow == 0 && !body.is_empty() && !body.starts_with('#') {
            while indents.last().is_some_and(|&i| i >= indent) {
                indents.pop();
            }
            indents.push(indent);
        }
        // `- - x` nests a sequence per dash on the line.
        let mut rest = body;
        let mut dashes = 0;
        while let Some(r) = rest.strip_prefix("- ") {
            dashes += 1;
            rest = r.trim_start_matches(' ');
        }
        let deep = |extra: usize, col: usize| {
            let depth = indents.len() + dashes + extra;
            (depth > MAX_DEPTH).then(|| Refused {
                at: Some((l + 1, col + 1)),
                message: format!(
                    "mappings and sequences nest more than {MAX_DEPTH} deep here, past the limit (docs/limits.md)"
                ),
            })
        };
        if let Some(r) = deep(0, indent) {
            return Some(r);
        }
        // Flow brackets outside quotes and comments; in block context only where a
        // value starts (after `: `, `- ` or at the start of the line).
        let mut quote: Option<char> = None;
        let mut value_starts = true;
        let mut prev = ' ';
        let mut chars = line.char_indices().peekable();
        while let Some((i, ch)) = chars.next() {
            match quote {
                Some('"') if ch == '\\' => {
                    chars.next();
                }
                Some(q) if ch == q => quote = None,
                Some(_) => {}
                None => match ch {
                    '#' if prev == ' ' || i == 0 => break,
                    '"' | '\'' if value_starts || flow > 0 => quote = Some(ch),
                    '[' | '{' if value_starts || flow > 0 => {
                        flow += 1;
                        let col = line[..i].chars().count();
                        if let Some(r) = deep(flow, col) {
                            return Some(r);
                        }
                    }
                    ']' | '}' if flow > 0 => flow -= 1,
                    _ => {}
                },
            }
            if quote.is_none() {
                value_starts = match ch {
                    ' ' => value_starts || matches!(prev, ':' | '-'),
                    ',' | '[' | '{' => flow > 0,
                    _ => false,
                };
            }
            prev = ch;
        }
    }
    None
}

/// A character YAML does not allow in its text: C0 controls but tab, line feed and
/// carriage return; DEL; C1 controls (YAML 1.2, 5.1). A byte-order mark is allowed.
fn forbidden(ch: char) -> bool {
    (ch.is_control() && !matches!(ch, '\t' | '\n' | '\r' | '\u{85}'))
        || matches!(ch, '\u{FFFE}' | '\u{FFFF}')
}

/// `s` with every control character written as an escape (`\u{1b}`), so that a message
/// quoting the user's text cannot clear the screen or move the cursor.
pub fn printable(s: &str) -> std::borrow::Cow<'_, str> {
    let bad = |c: char| {
        (c.is_control() && c != '\n')
            || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
    };
    if !s.chars().any(bad) {
        return std::borrow::Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if bad(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    std::borrow::Cow::Owned(out)
}
