//! The expressions of a mechanism file: a small language of scalars and
//! 3-vectors, parsed into a tree with the byte span of every node.
//!
//! ```text
//! expr    := sum
//! sum     := product (('+' | '-') product)*
//! product := unary (('*' | '/') unary)*
//! unary   := '-' unary | power
//! power   := postfix ('^' unary)?          (right-associative: 2^3^2 = 2^9)
//! postfix := primary ('.' ('x' | 'y' | 'z'))*
//! primary := number | name | name '(' args ')' | '(' expr ')'
//!          | '[' expr ',' expr ',' expr ']'
//! ```
//!
//! `-x^2` is `-(x^2)`, as in mathematics. A parse is bounded: at most
//! [`MAX_LEN`] bytes and [`MAX_DEPTH`] levels of nesting, so a hostile file
//! cannot exhaust the stack.

use std::fmt;

/// The longest expression, in bytes.
pub const MAX_LEN: usize = 4096;
/// The deepest nesting of brackets and operators.
pub const MAX_DEPTH: usize = 64;

/// A byte range in the expression's text.
pub type Span = (usize, usize);

/// A parse error: what, and where in the expression (byte offsets).
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    /// In words.
    pub message: String,
    /// Where.
    pub span: Span,
}

/// A node of the tree.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// What it is.
    pub kind: Kind,
    /// Where it is in the text.
    pub span: Span,
}

/// The kinds of nodes.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// A literal number.
    Number(f64),
    /// A name: a task coordinate, parameter, quantity, body size or
    /// constant.
    Name(String),
    /// `-a`.
    Neg(Box<Node>),
    /// `a op b`.
    Binary(BinOp, Box<Node>, Box<Node>),
    /// `f(a, …)`.
    Call(String, Vec<Node>),
    /// `[a, b, c]`.
    Vector(Box<[Node; 3]>),
    /// `v.x`, `v.y`, `v.z`.
    Component(Box<Node>, usize),
}

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/`.
    Div,
    /// `^`.
    Pow,
}

impl fmt::Display for BinOp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Add => "+",
            Self::Sub => "-",
            Self::Mul => "*",
            Self::Div => "/",
            Self::Pow => "^",
        })
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Sym(char),
    End,
}

struct Parser<'a> {
    text: &'a str,
    pos: usize,
    tok: Tok,
    tok_span: Span,
    depth: usize,
}

/// Parse `text` into a tree.
///
/// # Errors
/// The first syntax error, too long a text or too deep a nesting.
pub fn parse(text: &str) -> Result<Node, ParseError> {
    if text.len() > MAX_LEN {
        return Err(ParseError {
            message: format!(
                "the expression is {} bytes long, at most {MAX_LEN}",
                text.len()
            ),
            span: (0, 0),
        });
    }
    let mut p = Parser {
        text,
        pos: 0,
        tok: Tok::End,
        tok_span: (0, 0),
        depth: 0,
    };
    p.advance()?;
    if p.tok == Tok::End {
        return Err(ParseError {
            message: "empty expression".into(),
            span: (0, text.len()),
        });
    }
    let node = p.expr()?;
    if p.tok != Tok::End {
        return Err(p.unexpected("an operator or the end"));
    }
    Ok(node)
}

impl Parser<'_> {
    fn advance(&mut self) -> Result<(), ParseError> {
        let bytes = self.text.as_bytes();
        while self.pos < bytes.len() && (bytes[self.pos] as char).is_ascii_whitespace() {
            self.pos += 1;
        }
        let start = self.pos;
        let Some(c) = self.text[start..].chars().next() else {
            self.tok = Tok::End;
            self.tok_span = (start, start);
            return Ok(());
        };
        if c.is_ascii_digit()
            || (c == '.' && self.text[start + 1..].starts_with(|d: char| d.is_ascii_digit()))
        {
            let mut end = start;
            let mut seen_exp = false;
            while end < bytes.len() {
                let b = bytes[end] as char;
                if b.is_ascii_digit() || b == '.' {
                    end += 1;
                } else if (b == 'e' || b == 'E') && !seen_exp {
                    // An exponent only when a digit (after a sign) follows:
                    // `2e` is 2 times the constant e's neighbour, an error.
                    let rest = &self.text[end + 1..];
                    let digits = rest.trim_start_matches(['+', '-']);
                    if digits.starts_with(|d: char| d.is_ascii_digit())
                        && rest.len() - digits.len() <= 1
                    {
                        seen_exp = true;
                        end += 1 + (rest.len() - digits.len());
                    } else {
                        break;
                    }
                } else {
                    break;
                }
            }
            let s = &self.text[start..end];
            let v: f64 = s.parse().map_err(|_| ParseError {
                message: format!("'{s}' is not a number"),
                span: (start, end),
            })?;
            if !v.is_finite() {
                return Err(ParseError {
                    message: format!("'{s}' is too large for a number"),
                    span: (start, end),
                });
            }
            self.pos = end;
            self.tok = Tok::Num(v);
            self.tok_span = (start, end);
            return Ok(());
        }
        if c.is_alphabetic() || c == '_' {
            let mut end = start;
            for ch in self.text[start..].chars() {
                if ch.is_alphanumeric() || ch == '_' {
                    end += ch.len_utf8();
                } else {
                    break;
                }
            }
            self.pos = end;
            self.tok = Tok::Name(self.text[start..end].to_owned());
            self.tok_span = (start, end);
            return Ok(());
        }
        if "+-*/^(),[].".contains(c) {
            self.pos = start + 1;
            self.tok = Tok::Sym(c);
            self.tok_span = (start, start + 1);
            return Ok(());
        }
        Err(ParseError {
            message: format!("unexpected character '{c}'"),
            span: (start, start + c.len_utf8()),
        })
    }

    fn unexpected(&self, wanted: &str) -> ParseError {
        let got = match &self.tok {
            Tok::Num(_) | Tok::Name(_) => {
                format!("'{}'", &self.text[self.tok_span.0..self.tok_span.1])
            }
            Tok::Sym(c) => format!("'{c}'"),
            Tok::End => "the end".to_owned(),
        };
        ParseError {
            message: format!("expected {wanted}, found {got}"),
            span: self.tok_span,
        }
    }

    fn deeper(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ParseError {
                message: format!("the expression is nested more than {MAX_DEPTH} levels deep"),
                span: self.tok_span,
            });
        }
        Ok(())
    }

    fn expect(&mut self, c: char) -> Result<(), ParseError> {
        if self.tok == Tok::Sym(c) {
            self.advance()
        } else {
            Err(self.unexpected(&format!("'{c}'")))
        }
    }

    fn expr(&mut self) -> Result<Node, ParseError> {
        self.deeper()?;
        let mut lhs = self.product()?;
        while let Tok::Sym(c @ ('+' | '-')) = self.tok {
            self.advance()?;
            let rhs = self.product()?;
            let op = if c == '+' { BinOp::Add } else { BinOp::Sub };
            lhs = binary(op, lhs, rhs);
        }
        self.depth -= 1;
        Ok(lhs)
    }

    fn product(&mut self) -> Result<Node, ParseError> {
        let mut lhs = self.unary()?;
        while let Tok::Sym(c @ ('*' | '/')) = self.tok {
            self.advance()?;
            let rhs = self.unary()?;
            let op = if c == '*' { BinOp::Mul } else { BinOp::Div };
            lhs = binary(op, lhs, rhs);
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Node, ParseError> {
        if self.tok == Tok::Sym('-') {
            let start = self.tok_span.0;
            self.advance()?;
            self.deeper()?;
            let a = self.unary()?;
            self.depth -= 1;
            let span = (start, a.span.1);
            return Ok(Node {
                kind: Kind::Neg(Box::new(a)),
                span,
            });
        }
        if self.tok == Tok::Sym('+') {
            self.advance()?;
            self.deeper()?;
            let a = self.unary();
            self.depth -= 1;
            return a;
        }
        self.power()
    }

    fn power(&mut self) -> Result<Node, ParseError> {
        let base = self.postfix()?;
        if self.tok == Tok::Sym('^') {
            self.advance()?;
            self.deeper()?;
            let exp = self.unary()?;
            self.depth -= 1;
            return Ok(binary(BinOp::Pow, base, exp));
        }
        Ok(base)
    }

    fn postfix(&mut self) -> Result<Node, ParseError> {
        let mut node = self.primary()?;
        while self.tok == Tok::Sym('.') {
            self.advance()?;
            let k = match &self.tok {
                Tok::Name(n) if n == "x" => 0,
                Tok::Name(n) if n == "y" => 1,
                Tok::Name(n) if n == "z" => 2,
                _ => return Err(self.unexpected("a component x, y or z")),
            };
            let span = (node.span.0, self.tok_span.1);
            self.advance()?;
            node = Node {
                kind: Kind::Component(Box::new(node), k),
                span,
            };
        }
        Ok(node)
    }

    fn primary(&mut self) -> Result<Node, ParseError> {
        let span = self.tok_span;
        match self.tok.clone() {
            Tok::Num(v) => {
                self.advance()?;
                Ok(Node {
                    kind: Kind::Number(v),
                    span,
                })
            }
            Tok::Name(name) => {
                self.advance()?;
                if self.tok != Tok::Sym('(') {
                    return Ok(Node {
                        kind: Kind::Name(name),
                        span,
                    });
                }
                self.advance()?;
                let mut args = Vec::new();
                if self.tok != Tok::Sym(')') {
                    loop {
                        args.push(self.expr()?);
                        if self.tok == Tok::Sym(',') {
                            self.advance()?;
                            continue;
                        }
                        break;
                    }
                }
                let end = self.tok_span.1;
                self.expect(')')?;
                Ok(Node {
                    kind: Kind::Call(name, args),
                    span: (span.0, end),
                })
            }
            Tok::Sym('(') => {
                self.advance()?;
                let inner = self.expr()?;
                self.expect(')')?;
                Ok(inner)
            }
            Tok::Sym('[') => {
                self.advance()?;
                let a = self.expr()?;
                self.expect(',')?;
                let b = self.expr()?;
                self.expect(',')?;
                let c = self.expr()?;
                let end = self.tok_span.1;
                self.expect(']')?;
                Ok(Node {
                    kind: Kind::Vector(Box::new([a, b, c])),
                    span: (span.0, end),
                })
            }
            _ => Err(self.unexpected("a number, a name, '(' or '['")),
        }
    }
}

fn binary(op: BinOp, a: Node, b: Node) -> Node {
    let span = (a.span.0, b.span.1);
    Node {
        kind: Kind::Binary(op, Box::new(a), Box::new(b)),
        span,
    }
}

/// Every name a tree uses (not the functions'), in order of appearance.
pub fn names(node: &Node, out: &mut Vec<(String, Span)>) {
    match &node.kind {
        Kind::Number(_) => {}
        Kind::Name(n) => out.push((n.clone(), node.span)),
        Kind::Neg(a) | Kind::Component(a, _) => names(a, out),
        Kind::Binary(_, a, b) => {
            names(a, out);
            names(b, out);
        }
        Kind::Call(_, args) => args.iter().for_each(|a| names(a, out)),
        Kind::Vector(v) => v.iter().for_each(|a| names(a, out)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn show(n: &Node) -> String {
        match &n.kind {
            Kind::Number(v) => format!("{v}"),
            Kind::Name(s) => s.clone(),
            Kind::Neg(a) => format!("(-{})", show(a)),
            Kind::Binary(op, a, b) => format!("({} {op} {})", show(a), show(b)),
            Kind::Call(f, args) => {
                format!(
                    "{f}({})",
                    args.iter().map(show).collect::<Vec<_>>().join(", ")
                )
            }
            Kind::Vector(v) => format!("[{}, {}, {}]", show(&v[0]), show(&v[1]), show(&v[2])),
            Kind::Component(a, k) => format!("{}.{}", show(a), ["x", "y", "z"][*k]),
        }
    }

    #[test]
    fn precedence_and_associativity() {
        for (text, want) in [
            ("1 + 2 * 3", "(1 + (2 * 3))"),
            ("-x^2", "(-(x ^ 2))"),
            ("2^3^2", "(2 ^ (3 ^ 2))"),
            ("a - b - c", "((a - b) - c)"),
            ("a / b * c", "((a / b) * c)"),
            ("2^-1", "(2 ^ (-1))"),
            ("atan2(v.z, -dot(v, u))", "atan2(v.z, (-dot(v, u)))"),
            ("[1, 2e-3, .5].y", "[1, 0.002, 0.5].y"),
            ("1.5E+2 * α", "(150 * α)"),
        ] {
            assert_eq!(show(&parse(text).unwrap()), want, "{text}");
        }
    }

    #[test]
    fn errors_say_where() {
        for (text, at, word) in [
            ("1 +", 3, "expected a number"),
            ("(1", 2, "expected ')'"),
            ("1 $ 2", 2, "unexpected character"),
            ("[1, 2]", 5, "expected ','"),
            ("v.w", 2, "component"),
            ("", 0, "empty"),
            ("1 2", 2, "expected an operator"),
        ] {
            let e = parse(text).unwrap_err();
            assert_eq!(e.span.0, at, "{text}: {e:?}");
            assert!(e.message.contains(word), "{text}: {}", e.message);
        }
        let deep = format!("{}1{}", "(".repeat(100), ")".repeat(100));
        assert!(parse(&deep).unwrap_err().message.contains("nested"));
        let neg = format!("{}1", "-".repeat(100));
        assert!(parse(&neg).unwrap_err().message.contains("nested"));
        assert!(
            parse(&"1+".repeat(3000))
                .unwrap_err()
                .message
                .contains("bytes")
        );
        assert!(parse("1e999").unwrap_err().message.contains("too large"));
    }
}
