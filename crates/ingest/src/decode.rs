//! The bytes of a data file as text, before any parsing: UTF-8 (a byte-order
//! mark dropped), or UTF-16 little- or big-endian with its byte-order mark
//! (what Excel's "Unicode text" and some historians' exports write). The text
//! is the same as that of the UTF-8 file, so the file's lines are too.
//!
//! Anything else is refused, naming the first byte that is not UTF-8, its
//! offset and its line: mpm does not guess a legacy code page (Windows-1252,
//! Latin-1, …), since every byte is a character in some code page, and a wrong
//! guess would give tags and status strings other characters without a word.
//! A file with a NUL byte and no byte-order mark is UTF-16 without its mark,
//! and is refused too.

use crate::Result;
use encoding_rs::{DecoderResult, Encoding, UTF_16BE, UTF_16LE};

use crate::IngestError;
use crate::lines::LineCounter;

/// The advice of every refusal.
const EXPORT_UTF8: &str = "export the file as UTF-8 (or UTF-16 with a byte-order mark)";

/// The 1-based line of the byte just after `text` (the valid text before it).
fn line_of(text: &str) -> usize {
    LineCounter::new(text).line_at(text.len())
}

/// `bytes` as text (see the module doc); `shown` names the file in errors.
pub fn decode(bytes: Vec<u8>, shown: &str) -> Result<String> {
    let utf16: Option<(&'static Encoding, usize)> = match bytes.as_slice() {
        [0xFF, 0xFE, ..] => Some((UTF_16LE, 2)),
        [0xFE, 0xFF, ..] => Some((UTF_16BE, 2)),
        _ => None,
    };
    if let Some((encoding, bom)) = utf16 {
        return decode_utf16(encoding, &bytes[bom..], bom, shown);
    }
    let bom = if bytes.starts_with(&[0xEF, 0xBB, 0xBF]) {
        3
    } else {
        0
    };
    let mut bytes = bytes;
    bytes.drain(..bom);
    match String::from_utf8(bytes) {
        Ok(text) => {
            if bom == 0
                && let Some(nul) = text.find('\0')
            {
                return Err(IngestError::new(format!(
                    "{shown}: byte {nul} (line {}) is a NUL byte: UTF-16 text without a \
                     byte-order mark? {EXPORT_UTF8}",
                    line_of(&text[..nul])
                )));
            }
            Ok(text)
        }
        Err(err) => {
            let bytes = err.as_bytes();
            let valid = err.utf8_error().valid_up_to();
            let prefix = std::str::from_utf8(&bytes[..valid]).unwrap_or("");
            Err(IngestError::new(format!(
                "{shown}: byte {} (line {}) is 0x{:02X}, which is not UTF-8 text; {EXPORT_UTF8}",
                valid + bom,
                line_of(prefix),
                bytes[valid]
            )))
        }
    }
}

/// UTF-16 text after its byte-order mark (`bom` bytes, for the offsets).
fn decode_utf16(
    encoding: &'static Encoding,
    bytes: &[u8],
    bom: usize,
    shown: &str,
) -> Result<String> {
    let mut decoder = encoding.new_decoder_without_bom_handling();
    let capacity = decoder
        .max_utf8_buffer_length_without_replacement(bytes.len())
        .ok_or_else(|| IngestError::new(format!("{shown}: too large to decode")))?;
    let mut text = String::with_capacity(capacity);
    let (result, read) = decoder.decode_to_string_without_replacement(bytes, &mut text, true);
    match result {
        DecoderResult::InputEmpty => Ok(text),
        DecoderResult::Malformed(length, after) => {
            let offset = bom + read - usize::from(after) - usize::from(length);
            Err(IngestError::new(format!(
                "{shown}: byte {offset} (line {}) is not {} text (an unpaired surrogate or a \
                 last odd byte); {EXPORT_UTF8}",
                line_of(&text),
                encoding.name()
            )))
        }
        // The buffer holds the whole text: the worst case was asked for.
        DecoderResult::OutputFull => Err(IngestError::new(format!(
            "{shown}: cannot decode the {} text",
            encoding.name()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use crate::decode;

    fn utf16(text: &str, big_endian: bool) -> Vec<u8> {
        let mut bytes = if big_endian {
            vec![0xFE, 0xFF]
        } else {
            vec![0xFF, 0xFE]
        };
        for unit in text.encode_utf16() {
            let pair = if big_endian {
                unit.to_be_bytes()
            } else {
                unit.to_le_bytes()
            };
            bytes.extend(pair);
        }
        bytes
    }

    #[test]
    fn utf8_utf16_and_byte_order_marks_give_the_same_text() {
        let text = "t,TI-1 [°C]\r\n1,2.5\n";
        assert_eq!(decode(text.as_bytes().to_vec(), "f").unwrap(), text);
        let marked = [&[0xEF, 0xBB, 0xBF], text.as_bytes()].concat();
        assert_eq!(decode(marked, "f").unwrap(), text);
        assert_eq!(decode(utf16(text, false), "f").unwrap(), text);
        assert_eq!(decode(utf16(text, true), "f").unwrap(), text);
        assert_eq!(decode(Vec::new(), "f").unwrap(), "");
    }

    #[test]
    fn other_bytes_are_refused_naming_offset_and_line() {
        // Windows-1252 `°` on line 2, byte 9.
        let err = decode(b"t,u\r\n1,2 \xB0C\n".to_vec(), "f.csv").unwrap_err();
        assert_eq!(
            err.to_string(),
            "f.csv: byte 9 (line 2) is 0xB0, which is not UTF-8 text; export the file as UTF-8 \
             (or UTF-16 with a byte-order mark)"
        );
        // After a UTF-8 byte-order mark, offsets count it.
        let err = decode(b"\xEF\xBB\xBFt\n\xFF".to_vec(), "f").unwrap_err();
        assert!(err.to_string().contains("byte 5 (line 2) is 0xFF"), "{err}");
        // UTF-16 without its mark: NUL bytes.
        let bare = utf16("t,u\n1,2\n", false)[2..].to_vec();
        let err = decode(bare, "f").unwrap_err();
        assert!(
            err.to_string().contains("byte 1 (line 1) is a NUL byte"),
            "{err}"
        );
        // An unpaired surrogate on line 2; an odd last byte.
        let mut broken = utf16("t\n1", false);
        broken.extend([0x00, 0xD8, 0x31, 0x00]);
        let err = decode(broken, "f").unwrap_err();
        assert!(
            err.to_string().contains("byte 8 (line 2) is not UTF-16LE"),
            "{err}"
        );
        let mut odd = utf16("t\n", true);
        odd.push(0x31);
        let err = decode(odd, "f").unwrap_err();
        assert!(
            err.to_string().contains("byte 6 (line 2) is not UTF-16BE"),
            "{err}"
        );
    }
}
