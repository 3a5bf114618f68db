//! Height formulas y = h(x) of `Function` terrains, parsed by exmex.
//!
//! Why exmex: it is maintained (MIT/Apache), small (regex and smallvec), and
//! evaluates a parsed expression as a flat list of operations. The others
//! looked at were unmaintained (meval pulls a nom 1 that future compilers
//! reject, fasteval), relicensed to AGPL (evalexpr 12+) or languages, not
//! formulas (rhai's `^` is xor). Three of exmex's rules differ from the
//! scene contract's notation, so a lexer here runs first:
//! - exmex binds a unary minus before `^` (`-x^2` is x², its documented
//!   rule): a minus in front of a power is refused with a hint, never
//!   silently read the other way;
//! - exmex reads no exponents (`1e-3`): numbers are handed over in full
//!   decimals;
//! - exmex would take any unknown word for a variable and fail late with
//!   an unreadable message: names are checked against the contract's list
//!   (the variable `x`, `sin cos tan exp ln sqrt abs`, the constant `pi`).

use exmex::prelude::*;

/// The functions a height formula may call.
pub const FUNCTIONS: [&str; 7] = ["sin", "cos", "tan", "exp", "ln", "sqrt", "abs"];

/// Why a formula was refused: where (1-based character in the formula, if
/// known) and what.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{reason}", at.map_or(String::new(), |c| format!("at character {c} of the formula: ")))]
pub struct FormulaError {
    /// 1-based character position in the formula.
    pub at: Option<usize>,
    /// What is wrong.
    pub reason: String,
}

/// A parsed height formula h(x).
#[derive(Clone, Debug)]
pub struct Formula(FlatEx<f64>);

impl Formula {
    /// Parses `text`, a formula in x (docs/src/scenes.md).
    pub fn parse(text: &str) -> Result<Self, FormulaError> {
        let rewritten = check_tokens(text)?;
        exmex::parse::<f64>(&rewritten)
            .map(Formula)
            .map_err(|e| FormulaError {
                at: None,
                reason: format!("syntax error: {}", readable(e.msg())),
            })
    }

    /// h(x); non-finite where the formula is (ln of a negative, x/0).
    pub fn at(&self, x: f64) -> f64 {
        let value = if self.0.var_names().is_empty() {
            self.0.eval(&[])
        } else {
            self.0.eval(&[x])
        };
        value.unwrap_or(f64::NAN)
    }
}

/// exmex's message up to the debug dump of its operators.
fn readable(message: &str) -> &str {
    let cut = [", Operator", ", left:", " Operator {"]
        .iter()
        .filter_map(|m| message.find(m))
        .min()
        .unwrap_or(message.len());
    &message[..cut]
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Token {
    Number,
    Name,
    Operator(char),
    Open,
    Close,
}

/// Checks every token against the contract and returns the formula in
/// exmex's spelling (`pi` → `PI`).
fn check_tokens(text: &str) -> Result<String, FormulaError> {
    let chars: Vec<char> = text.chars().collect();
    let tokens = lex(&chars)?;
    let mut out = String::with_capacity(text.len());
    for (k, &(token, start, end)) in tokens.iter().enumerate() {
        let word: String = chars[start..end].iter().collect();
        let fail = |reason: String| FormulaError {
            at: Some(start + 1),
            reason,
        };
        match token {
            Token::Name if word == "pi" => out.push_str("PI"),
            Token::Name if word == "x" => out.push('x'),
            Token::Name if FUNCTIONS.contains(&word.as_str()) => {
                if tokens.get(k + 1).map(|t| t.0) != Some(Token::Open) {
                    return Err(fail(format!("`{word}` is a function: write {word}(...)")));
                }
                out.push_str(&word);
            }
            Token::Name => {
                return Err(fail(format!(
                    "unknown name `{word}`: the variable is x, the functions are {}, the constant is pi",
                    FUNCTIONS.join(" ")
                )));
            }
            Token::Operator('-') if is_unary(&tokens, k) && power_follows(&tokens, k) => {
                return Err(fail(
                    "a minus sign in front of a power is ambiguous to the parser: write -(a^b) or (-a)^b"
                        .into(),
                ));
            }
            // exmex reads no exponents (1e-3): hand it the number in full decimals.
            Token::Number => match word.parse::<f64>() {
                Ok(value) => out.push_str(&value.to_string()),
                Err(_) => return Err(fail(format!("`{word}` is not a number"))),
            },
            _ => out.push_str(&word),
        }
        out.push(' ');
    }
    if tokens.is_empty() {
        return Err(FormulaError {
            at: None,
            reason: "the formula is empty".into(),
        });
    }
    Ok(out)
}

/// Tokens with their character ranges.
fn lex(chars: &[char]) -> Result<Vec<(Token, usize, usize)>, FormulaError> {
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        let token = match c {
            _ if c.is_whitespace() => {
                i += 1;
                continue;
            }
            '0'..='9' | '.' => {
                i = number_end(chars, i);
                Token::Number
            }
            _ if c.is_ascii_alphabetic() || c == '_' => {
                while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                    i += 1;
                }
                Token::Name
            }
            '+' | '-' | '*' | '/' | '^' => {
                i += 1;
                Token::Operator(c)
            }
            '(' => {
                i += 1;
                Token::Open
            }
            ')' => {
                i += 1;
                Token::Close
            }
            _ => {
                return Err(FormulaError {
                    at: Some(i + 1),
                    reason: format!(
                        "unexpected `{c}`: a formula has numbers, x, pi, + - * / ^, parentheses and {}",
                        FUNCTIONS.join(" ")
                    ),
                });
            }
        };
        tokens.push((token, start, i));
    }
    Ok(tokens)
}

/// End of a number literal starting at `i` (digits, a point, an exponent).
fn number_end(chars: &[char], mut i: usize) -> usize {
    let digit = |i: usize| {
        chars
            .get(i)
            .is_some_and(|c| c.is_ascii_digit() || *c == '.')
    };
    while digit(i) {
        i += 1;
    }
    let exponent = matches!(chars.get(i), Some('e' | 'E'));
    let signed = matches!(chars.get(i + 1), Some('+' | '-'));
    let exponent_digits = chars
        .get(i + 1 + signed as usize)
        .is_some_and(char::is_ascii_digit);
    if exponent && exponent_digits {
        i += 1 + signed as usize;
        while digit(i) {
            i += 1;
        }
    }
    i
}

/// Whether the `-` at `k` is a sign (nothing, `(` or an operator before it).
fn is_unary(tokens: &[(Token, usize, usize)], k: usize) -> bool {
    k == 0 || matches!(tokens[k - 1].0, Token::Open | Token::Operator(_))
}

/// Whether the operand of the sign at `k` is raised to a power.
fn power_follows(tokens: &[(Token, usize, usize)], k: usize) -> bool {
    let mut i = k + 1;
    // A function's name before its argument list.
    if tokens.get(i).map(|t| t.0) == Some(Token::Name)
        && tokens.get(i + 1).map(|t| t.0) == Some(Token::Open)
    {
        i += 1;
    }
    match tokens.get(i).map(|t| t.0) {
        Some(Token::Number | Token::Name) => i += 1,
        Some(Token::Open) => {
            let mut depth = 0usize;
            while let Some(&(t, _, _)) = tokens.get(i) {
                i += 1;
                match t {
                    Token::Open => depth += 1,
                    Token::Close if depth == 1 => break,
                    Token::Close => depth = depth.saturating_sub(1),
                    _ => {}
                }
            }
        }
        _ => return false,
    }
    tokens.get(i).map(|t| t.0) == Some(Token::Operator('^'))
}
