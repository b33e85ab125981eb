//! All YAML reading of gdmi sits behind [`read`]: serde (through the maintained
//! `serde_norway` fork) for the typed tree, and yaml-rust2's event parser for the places
//! of the nodes, so that checks made after parsing can still point at a line and column.

use crate::error::{FieldPath, Seg, SpecError};
use serde::de::DeserializeOwned;
use std::path::Path;
use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::Marker;

mod text;
use text::precheck;
pub use text::{printable, read_file, readable, MAX_BYTES, MAX_DEPTH};

/// Where each node of a YAML document is.
#[derive(Debug, Default)]
pub struct Locator {
    root: Option<Node>,
}

type Place = (usize, usize);

#[derive(Debug)]
struct Node {
    at: Place,
    kind: NodeKind,
}

#[derive(Debug)]
enum NodeKind {
    Scalar(String),
    /// Entries: key, the key's place, value.
    Map(Vec<(String, Place, Node)>),
    Seq(Vec<Node>),
}

impl Locator {
    fn walk(&self, path: &FieldPath) -> (Option<&Node>, Option<Place>) {
        let Some(mut node) = self.root.as_ref() else {
            return (None, None);
        };
        let mut key_at = None;
        for seg in &path.0 {
            let next = match (&node.kind, seg) {
                (NodeKind::Map(entries), Seg::Key(k)) => entries
                    .iter()
                    .find(|(key, _, _)| key == k)
                    .map(|(_, at, v)| (Some(*at), v)),
                (NodeKind::Seq(items), Seg::Index(i)) => items.get(*i).map(|v| (None, v)),
                _ => None,
            };
            match next {
                Some((at, n)) => {
                    key_at = at;
                    node = n;
                }
                None => return (Some(node), None),
            }
        }
        (Some(node), key_at)
    }

    /// The 1-based line and column of the node at `path`, or of its nearest ancestor that
    /// exists (a missing field points at the mapping that lacks it).
    pub fn position(&self, path: &FieldPath) -> Option<(usize, usize)> {
        self.walk(path).0.map(|n| n.at)
    }

    /// The place of the key that names the node at `path` (for errors about the key
    /// itself: an unknown name); the node's own place when it has no key.
    pub fn key_position(&self, path: &FieldPath) -> Option<(usize, usize)> {
        match self.walk(path) {
            (_, Some(at)) => Some(at),
            (node, None) => node.map(|n| n.at),
        }
    }
}

/// A problem found while building the node tree.
struct Found {
    at: Place,
    path: FieldPath,
    message: String,
}

/// Builds the node tree from parser events; notes duplicate keys and extra documents.
#[derive(Default)]
struct Builder {
    /// Open collections, each with the key (and its place) awaiting a value in a map.
    stack: Vec<(Node, Option<(String, Place)>)>,
    /// The keys seen in each open collection (a map's; a sequence's stays empty), so that
    /// a duplicate is found in constant time however many keys a map has.
    keys: Vec<std::collections::HashSet<String>>,
    root: Option<Node>,
    documents: usize,
    problem: Option<Found>,
}

impl Builder {
    /// The path to the value about to be added to the innermost open collection.
    fn path(&self) -> FieldPath {
        let mut p = FieldPath::root();
        for (node, key) in &self.stack {
            match (&node.kind, key) {
                (NodeKind::Map(_), Some((k, _))) => p = p.key(k),
                (NodeKind::Seq(items), _) => p = p.index(items.len()),
                _ => {}
            }
        }
        p
    }

    fn push_value(&mut self, node: Node) {
        let path = self.path();
        let Some((parent, key)) = self.stack.last_mut() else {
            if self.root.is_none() {
                self.root = Some(node);
            }
            return;
        };
        match &mut parent.kind {
            NodeKind::Seq(items) => items.push(node),
            NodeKind::Map(entries) => match key.take() {
                Some((k, at)) => entries.push((k, at, node)),
                None => {
                    let name = match &node.kind {
                        NodeKind::Scalar(s) => s.clone(),
                        _ => String::new(),
                    };
                    if entries.is_empty() && node.at < parent.at {
                        // A block mapping's event comes after its first key.
                        parent.at = node.at;
                    }
                    let seen = self
                        .keys
                        .last_mut()
                        .is_some_and(|k| !k.insert(name.clone()));
                    if self.problem.is_none() && seen {
                        self.problem = Some(Found {
                            at: node.at,
                            path: path.key(&name),
                            message: format!("the key `{name}` appears twice in this mapping"),
                        });
                    }
                    *key = Some((name, node.at));
                }
            },
            NodeKind::Scalar(_) => {}
        }
    }

    fn open(&mut self, at: Place, kind: NodeKind) {
        self.stack.push((Node { at, kind }, None));
        self.keys.push(Default::default());
    }
}

impl MarkedEventReceiver for Builder {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        let at = (mark.line(), mark.col() + 1);
        match ev {
            Event::DocumentStart => {
                self.documents += 1;
                if self.documents == 2 && self.problem.is_none() {
                    self.problem = Some(Found {
                        at,
                        path: FieldPath::root(),
                        message: "expected one YAML document, found a second one here".into(),
                    });
                }
            }
            Event::Scalar(value, ..) => self.push_value(Node {
                at,
                kind: NodeKind::Scalar(value),
            }),
            Event::Alias(_) => self.push_value(Node {
                at,
                kind: NodeKind::Scalar(String::new()),
            }),
            Event::MappingStart(..) => self.open(at, NodeKind::Map(vec![])),
            Event::SequenceStart(..) => self.open(at, NodeKind::Seq(vec![])),
            Event::MappingEnd | Event::SequenceEnd => {
                self.keys.pop();
                if let Some((node, _)) = self.stack.pop() {
                    self.push_value(node);
                }
            }
            _ => {}
        }
    }
}

/// Parses `text` (the contents of `file`) into `T`, with a locator for later checks.
///
/// A first pass with yaml-rust2's parser finds syntax errors, duplicate keys, extra
/// documents and files that are empty or not a mapping, each at its own place; then
/// serde reads the typed tree, its type errors carrying their line, column and field.
pub fn read<T: DeserializeOwned>(file: &Path, text: &str) -> Result<(T, Locator), SpecError> {
    let error = |at: Option<Place>, field: String, message: String| SpecError {
        file: file.to_path_buf(),
        position: at,
        field,
        message,
    };
    // A byte-order mark may open a YAML stream (YAML 1.2, 5.2); it is no part of the text.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Some(found) = precheck(text) {
        return Err(error(found.at, String::new(), found.message));
    }
    let mut builder = Builder::default();
    let mut parser = Parser::new_from_str(text);
    if let Err(e) = parser.load(&mut builder, true) {
        // libyaml (behind serde) words syntax errors better and places them where the
        // text goes wrong; yaml-rust2's own report is the fallback.
        let mut err = match serde_yaml::from_str::<serde_yaml::Value>(text) {
            Err(se) if se.location().is_some() => {
                let mut m = from_serde(file, &se);
                m.message = format!("YAML syntax error: {}", m.message);
                m
            }
            _ => error(
                Some((e.marker().line(), e.marker().col() + 1)),
                String::new(),
                format!("YAML syntax error: {}", e.info()),
            ),
        };
        let line = err.position.map_or(0, |p| p.0);
        let holds = text.lines().nth(line.saturating_sub(1));
        if holds.is_some_and(|l| l.contains(":\t")) {
            err.message.push_str(
                " (a tab follows a `:` on this line: YAML 1.2 allows it, but the YAML reader gdmi uses needs a space there)",
            );
        } else if holds.is_some_and(|l| l.contains('\t')) {
            err.message
                .push_str(" (this line holds a tab: YAML indents with spaces only)");
        }
        return Err(err);
    }
    if let Some(found) = builder.problem {
        return Err(error(Some(found.at), found.path.to_string(), found.message));
    }
    match &builder.root {
        None => {
            return Err(error(
                None,
                String::new(),
                "the file is empty; expected a mapping of fields".into(),
            ))
        }
        Some(Node {
            kind: NodeKind::Map(_),
            ..
        }) => {}
        Some(node) => {
            return Err(error(
                Some(node.at),
                String::new(),
                "expected a mapping of fields (`name: value` lines) at the top of the file".into(),
            ))
        }
    }
    let value: T = serde_yaml::from_str(text).map_err(|e| from_serde(file, &e))?;
    Ok((value, Locator { root: builder.root }))
}

/// Reads `text` (the contents of `file`) again as `T`, once [`read`] has found it well
/// formed: a second typed view of the same document, with serde's places and fields.
pub fn read_again<T: DeserializeOwned>(file: &Path, text: &str) -> Result<T, SpecError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    serde_yaml::from_str(text).map_err(|e| from_serde(file, &e))
}

/// Turns serde's message `path: what at line L column C` into our form.
fn from_serde(file: &Path, e: &serde_yaml::Error) -> SpecError {
    let mut message = e.to_string();
    // The message ends with the place we print in front; keep any other place it names.
    if let Some(l) = e.location() {
        let suffix = format!(" at line {} column {}", l.line(), l.column());
        if let Some(at) = message.find(&suffix) {
            message.replace_range(at..at + suffix.len(), "");
        }
    }
    let (field, message) = split_field(&message);
    let message = gdmi_core::methods::in_words(&message);
    SpecError {
        file: file.to_path_buf(),
        position: e.location().map(|l| (l.line(), l.column())),
        field,
        message,
    }
}

/// serde prefixes a message with the path of the field (`actions[0].range: invalid ...`).
fn split_field(message: &str) -> (String, String) {
    if let Some((head, rest)) = message.split_once(": ") {
        let is_path = !head.is_empty()
            && head
                .chars()
                .all(|c| c.is_alphanumeric() || "_-.[]".contains(c));
        if is_path {
            return (head.to_string(), rest.to_string());
        }
    }
    (String::new(), message.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_of_nested_nodes() {
        let text = "a: 1\nb:\n  - x: 2\n    y: [3, 4]\n  - {x: 5}\n";
        let (_, loc): (serde_yaml::Value, _) = read(Path::new("t.yaml"), text).unwrap();
        let p = FieldPath::root();
        assert_eq!(loc.position(&p.key("a")), Some((1, 4)));
        assert_eq!(
            loc.key_position(&p.key("b").index(0).key("y")),
            Some((4, 5))
        );
        // A block mapping is placed at its first key.
        assert_eq!(loc.position(&p.key("b").index(0)), Some((3, 5)));
        assert_eq!(loc.position(&p.key("b").index(0).key("y")), Some((4, 8)));
        assert_eq!(
            loc.position(&p.key("b").index(0).key("y").index(1)),
            Some((4, 12))
        );
        assert_eq!(loc.position(&p.key("b").index(1).key("x")), Some((5, 9)));
        // A missing field points at the mapping that should hold it.
        assert_eq!(loc.position(&p.key("b").index(1).key("z")), Some((5, 5)));
    }

    #[test]
    fn structural_problems_are_found_at_their_place() {
        let e = read::<serde_yaml::Value>(Path::new("d.yaml"), "a: 1\nb:\n  c: 2\n  c: 3\n")
            .unwrap_err();
        assert_eq!((e.position, e.field.as_str()), (Some((4, 3)), "b.c"));
        assert!(e.message.contains("twice"), "{e}");
        let e = read::<serde_yaml::Value>(Path::new("e.yaml"), "# nothing\n").unwrap_err();
        assert!(e.message.contains("empty"), "{e}");
        let e = read::<serde_yaml::Value>(Path::new("l.yaml"), "- 1\n- 2\n").unwrap_err();
        assert!(e.message.contains("mapping"), "{e}");
        let e = read::<serde_yaml::Value>(Path::new("m.yaml"), "a: 1\n---\nb: 2\n").unwrap_err();
        assert_eq!(e.position.map(|p| p.0), Some(2));
        let e = read::<serde_yaml::Value>(Path::new("s.yaml"), "a: {b: 1\nc: 2\n").unwrap_err();
        assert!(e.message.starts_with("YAML syntax error"), "{e}");
    }

    #[test]
    fn serde_errors_keep_their_place_and_field() {
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct T {
            n: Vec<f64>,
        }
        let e = read::<T>(Path::new("s.yaml"), "n: [1, oops]\n").unwrap_err();
        assert_eq!(e.position, Some((1, 8)));
        assert_eq!(e.field, "n[1]");
        assert!(e.message.contains("expected a number"), "{}", e.message);
        assert!(e.to_string().starts_with("s.yaml:1:8: n[1]: "), "{e}");
    }
}
