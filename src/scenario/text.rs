//! Reading an input file (a scenario, sweep or claims file) as text and parsing its TOML, so
//! that no message ever echoes more of a file than a short, escaped excerpt. A path may name
//! anything (`/proc/self/environ`, a symlink to `/etc/shadow`): a file that is not text is
//! refused before it is parsed, saying why and at which byte, and a parse error quotes at most
//! [`EXCERPT_CHARS`] characters of the offending line, with control characters escaped, never
//! the toml crate's own rendering (which prints the whole line, whatever it holds).

use std::io::Read as _;
use std::path::Path;

use crate::error::InputError;

/// The largest scenario or sweep file read, bytes: the largest shipped file is under 5 KiB.
pub const MAX_INPUT_BYTES: u64 = 1 << 20;

/// At most this many characters of a file's line are quoted in a message: enough to see the
/// key and value at fault on a line of a hand-written file, too few to dump a file that is not
/// one (a single-line `/proc/self/environ` holds the whole environment).
pub const EXCERPT_CHARS: usize = 80;

/// A string quoted inside a parser's message (a value, a key, a variant) is cut to this many
/// characters: serde quotes the offending value whole, however long.
const QUOTED_CHARS: usize = 40;

/// Reads an input file: only a regular file of at most [`MAX_INPUT_BYTES`], as UTF-8 text
/// without NUL bytes. A device, a pipe or a folder is refused before a byte is read, so
/// `run /dev/zero` cannot exhaust memory; the size is enforced on the bytes read (at most
/// one past the limit), not on the size the file system lists, which is 0 for `/proc` files.
pub fn read_input(path: &Path) -> Result<String, InputError> {
    let file = path.display().to_string();
    let refuse = |rule: String| InputError::Argument {
        message: format!("{file}: {rule}"),
    };
    let meta = std::fs::metadata(path).map_err(|source| InputError::Read {
        file: file.clone(),
        source,
    })?;
    if !meta.is_file() {
        return Err(refuse(
            "not a regular file (a folder, device or pipe); give a .toml file".into(),
        ));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(refuse(format!(
            "{} bytes; an input file may hold at most {MAX_INPUT_BYTES} (1 MiB)",
            meta.len()
        )));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|source| InputError::Read {
            file: file.clone(),
            source,
        })?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(refuse(format!(
            "holds more than {MAX_INPUT_BYTES} bytes (its listed size was {}); an input file may \
             hold at most 1 MiB",
            meta.len()
        )));
    }
    text(bytes).map_err(refuse)
}

/// `bytes` as text, or why they are not: the first NUL byte or invalid UTF-8 sequence, by
/// byte offset, whichever comes first. A TOML file may hold neither (TOML 1.0, "a TOML file
/// must be a valid UTF-8 encoded Unicode document", and NUL is a control character it
/// forbids outside escapes), so nothing valid is refused.
fn text(bytes: Vec<u8>) -> Result<String, String> {
    let nul = bytes.iter().position(|&b| b == 0);
    let invalid = std::str::from_utf8(&bytes).err().map(|e| e.valid_up_to());
    match (nul, invalid) {
        (Some(n), i) if i.is_none_or(|i| n < i) => Err(format!(
            "not a text file (a NUL byte at byte offset {n}); give a .toml file"
        )),
        (_, Some(i)) => Err(format!(
            "not UTF-8 text (an invalid byte at byte offset {i}); give a .toml file"
        )),
        _ => Ok(String::from_utf8(bytes).expect("checked above")),
    }
}

/// Deserializes TOML `text` into `T`, unknown keys and wrong types refused as
/// [`InputError::Schema`] naming `source`, the key path, the line and column and the parser's
/// message, with a clipped excerpt of the line: the one reader of scenario, sweep and claims
/// files.
pub fn from_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    source: &str,
) -> Result<T, InputError> {
    let deserializer = toml::Deserializer::parse(text).map_err(|e| InputError::Schema {
        file: source.to_string(),
        key: String::new(),
        message: describe(text, &e),
    })?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path = e.path().to_string();
        InputError::Schema {
            file: source.to_string(),
            key: if path == "." || path.is_empty() {
                String::new()
            } else {
                format!("in `{}`: ", excerpt(&path, EXCERPT_CHARS))
            },
            message: describe(text, &e.into_inner()),
        }
    })
}

/// `s` with control and bidirectional-formatting characters escaped (they could move a
/// terminal's cursor or reorder what a reader sees) and cut to `max` characters, `...` marking
/// the cut.
pub fn excerpt(s: &str, max: usize) -> String {
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i == max {
            out.push_str("...");
            break;
        }
        let bidi = matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}');
        if c.is_control() || bidi {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// A toml error as one line: where (line and column, counted as the toml crate counts them),
/// its message with every quoted string clipped, and an excerpt of the line around the spot.
fn describe(text: &str, e: &toml::de::Error) -> String {
    let message = excerpt(&clip_quoted(e.message().trim_end()), 4 * EXCERPT_CHARS);
    let Some(start) = e.span().map(|s| s.start.min(text.len())) else {
        return message;
    };
    // The span starts on a character boundary of valid UTF-8; `floor` guards a stray one.
    let start = (0..=start)
        .rev()
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line_no = text[..line_start].matches('\n').count() + 1;
    let column = text[line_start..start].chars().count();
    let line = &text[line_start..line_end];
    // A window of the line that holds the spot: from half a window before it.
    let skip = column.saturating_sub(EXCERPT_CHARS / 2);
    let window: String = line.chars().skip(skip).collect();
    let near = format!(
        "{}{}",
        if skip > 0 { "..." } else { "" },
        excerpt(window.trim_end_matches('\r'), EXCERPT_CHARS)
    );
    format!(
        "line {line_no}, column {}: {message} (at `{near}`)",
        column + 1
    )
}

/// `message` with every string quoted in it ("..." or `...`) cut to [`QUOTED_CHARS`].
fn clip_quoted(message: &str) -> String {
    let chars: Vec<char> = message.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        out.push(c);
        i += 1;
        if c != '"' && c != '`' {
            continue;
        }
        // The closing quote, skipping escaped characters (serde quotes with `{:?}`).
        let mut j = i;
        while j < chars.len() && chars[j] != c {
            j += if chars[j] == '\\' { 2 } else { 1 };
        }
        let end = j.min(chars.len());
        let inner = &chars[i..end];
        if inner.len() > QUOTED_CHARS {
            out.extend(&inner[..QUOTED_CHARS]);
            out.push_str("...");
        } else {
            out.extend(inner);
        }
        if end < chars.len() {
            out.push(c);
        }
        i = end + 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_excerpt_escapes_and_clips() {
        assert_eq!(excerpt("a\0b\x1b[2J", 80), "a\\u{0}b\\u{1b}[2J");
        assert_eq!(excerpt(&"x".repeat(100), 5), "xxxxx...");
    }

    #[test]
    fn a_long_quoted_value_is_clipped_and_the_rest_kept() {
        let long = "s".repeat(100);
        let clipped = clip_quoted(&format!("invalid type: string \"{long}\", expected f64"));
        assert_eq!(
            clipped,
            format!(
                "invalid type: string \"{}...\", expected f64",
                "s".repeat(QUOTED_CHARS)
            )
        );
        assert_eq!(
            clip_quoted("unknown field `a`, `b`"),
            "unknown field `a`, `b`"
        );
    }

    #[test]
    fn non_text_is_named_by_its_first_offending_byte() {
        assert!(
            text(b"a=1\0\xff".to_vec())
                .unwrap_err()
                .contains("NUL byte at byte offset 3")
        );
        assert!(
            text(b"a=\xff\0".to_vec())
                .unwrap_err()
                .contains("invalid byte at byte offset 2")
        );
        assert_eq!(text(b"a = 1\n".to_vec()).unwrap(), "a = 1\n");
    }
}
