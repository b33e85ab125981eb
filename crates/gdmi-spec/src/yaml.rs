//! All YAML reading of gdmi sits behind [`read`]: serde (through the maintained
//! `serde_norway` fork) for the typed tree, and yaml-rust2's event parser for the places
//! of the nodes, so that checks made after parsing can still point at a line and column.

use crate::error::{FieldPath, Seg, SpecError};
use serde::de::DeserializeOwned;
use std::path::Path;
use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::Marker;

/// Where each node of a YAML document is.
#[derive(Debug, Default)]
pub struct Locator {
    root: Option<Node>,
}

#[derive(Debug)]
struct Node {
    line: usize,
    col: usize,
    kind: NodeKind,
}

#[derive(Debug)]
enum NodeKind {
    Scalar(String),
    Map(Vec<(String, Node)>),
    Seq(Vec<Node>),
}

impl Locator {
    /// The 1-based line and column of the node at `path`, or of its nearest ancestor that
    /// exists (a missing field points at the mapping that lacks it).
    pub fn position(&self, path: &FieldPath) -> Option<(usize, usize)> {
        let mut node = self.root.as_ref()?;
        for seg in &path.0 {
            let next = match (&node.kind, seg) {
                (NodeKind::Map(entries), Seg::Key(k)) => {
                    entries.iter().find(|(key, _)| key == k).map(|(_, v)| v)
                }
                (NodeKind::Seq(items), Seg::Index(i)) => items.get(*i),
                _ => None,
            };
            match next {
                Some(n) => node = n,
                None => break,
            }
        }
        Some((node.line, node.col))
    }
}

/// Builds the node tree from parser events.
#[derive(Default)]
struct Builder {
    stack: Vec<(Node, Option<String>)>,
    root: Option<Node>,
}

impl Builder {
    fn push_value(&mut self, node: Node) {
        match self.stack.last_mut() {
            None => {
                if self.root.is_none() {
                    self.root = Some(node);
                }
            }
            Some((parent, key)) => match &mut parent.kind {
                NodeKind::Seq(items) => items.push(node),
                NodeKind::Map(entries) => match key.take() {
                    Some(k) => entries.push((k, node)),
                    None => {
                        *key = Some(match &node.kind {
                            NodeKind::Scalar(s) => s.clone(),
                            _ => String::new(),
                        })
                    }
                },
                NodeKind::Scalar(_) => {}
            },
        }
    }
}

impl MarkedEventReceiver for Builder {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        let (line, col) = (mark.line(), mark.col() + 1);
        match ev {
            Event::Scalar(value, ..) => self.push_value(Node {
                line,
                col,
                kind: NodeKind::Scalar(value),
            }),
            Event::Alias(_) => self.push_value(Node {
                line,
                col,
                kind: NodeKind::Scalar(String::new()),
            }),
            Event::MappingStart(..) => self.stack.push((
                Node {
                    line,
                    col,
                    kind: NodeKind::Map(vec![]),
                },
                None,
            )),
            Event::SequenceStart(..) => self.stack.push((
                Node {
                    line,
                    col,
                    kind: NodeKind::Seq(vec![]),
                },
                None,
            )),
            Event::MappingEnd | Event::SequenceEnd => {
                if let Some((node, _)) = self.stack.pop() {
                    self.push_value(node);
                }
            }
            _ => {}
        }
    }
}

/// Parses `text` (the contents of `file`) into `T`, with a locator for later checks.
/// Syntax and type errors carry serde's own line, column and field path.
pub fn read<T: DeserializeOwned>(file: &Path, text: &str) -> Result<(T, Locator), SpecError> {
    let value: T = serde_yaml::from_str(text).map_err(|e| from_serde(file, &e))?;
    let mut builder = Builder::default();
    let mut parser = Parser::new_from_str(text);
    let locator = match parser.load(&mut builder, false) {
        Ok(()) => Locator { root: builder.root },
        Err(_) => Locator::default(),
    };
    Ok((value, locator))
}

/// Turns serde's message `path: what at line L column C` into our form.
fn from_serde(file: &Path, e: &serde_yaml::Error) -> SpecError {
    let mut message = e.to_string();
    if let Some(at) = message.rfind(" at line ") {
        message.truncate(at);
    }
    let (field, message) = split_field(&message);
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
    fn serde_errors_keep_their_place_and_field() {
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct T {
            n: Vec<f64>,
        }
        let e = read::<T>(Path::new("s.yaml"), "n: [1, oops]\n").unwrap_err();
        assert_eq!(e.position, Some((1, 8)));
        assert_eq!(e.field, "n[1]");
        assert!(e.message.contains("expected f64"), "{}", e.message);
        assert!(e.to_string().starts_with("s.yaml:1:8: n[1]: "), "{e}");
    }
}
