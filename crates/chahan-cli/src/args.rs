//! A small argument parser whose errors name the flag and the value.

pub enum CliError {
    /// Bad command line: exit 2.
    Usage(String),
    /// The command ran and failed (unreadable or malformed file, step refused): exit 1.
    Failed(String),
}

pub struct Args {
    items: Vec<Option<String>>,
}

impl Args {
    pub fn new(argv: &[String]) -> Args {
        Args {
            items: argv.iter().cloned().map(Some).collect(),
        }
    }

    pub fn flag(&mut self, name: &str) -> bool {
        let mut found = false;
        for item in self.items.iter_mut() {
            if item.as_deref() == Some(name) {
                *item = None;
                found = true;
            }
        }
        found
    }

    /// `--name VALUE` or `--name=VALUE`.
    pub fn value(&mut self, name: &str) -> Result<Option<String>, CliError> {
        let prefix = format!("{name}=");
        for i in 0..self.items.len() {
            let Some(item) = self.items[i].clone() else {
                continue;
            };
            if item == name {
                self.items[i] = None;
                let v = self.items.get_mut(i + 1).and_then(Option::take);
                return v
                    .map(Some)
                    .ok_or_else(|| CliError::Usage(format!("{name} needs a value")));
            }
            if let Some(v) = item.strip_prefix(&prefix) {
                self.items[i] = None;
                return Ok(Some(v.to_string()));
            }
        }
        Ok(None)
    }

    pub fn number<T: std::str::FromStr>(&mut self, name: &str) -> Result<Option<T>, CliError> {
        match self.value(name)? {
            None => Ok(None),
            Some(s) => s
                .parse::<T>()
                .map(Some)
                .map_err(|_| CliError::Usage(format!("{name} `{s}` is not a valid number"))),
        }
    }

    pub fn positional(&mut self, what: &str) -> Result<String, CliError> {
        for item in self.items.iter_mut() {
            if let Some(s) = item {
                if !s.starts_with("--") {
                    return Ok(item.take().unwrap());
                }
            }
        }
        Err(CliError::Usage(format!("missing {what}")))
    }

    /// Refuses whatever was not consumed.
    pub fn finish(self) -> Result<(), CliError> {
        match self.items.into_iter().flatten().next() {
            None => Ok(()),
            Some(s) if s.starts_with("--") => Err(CliError::Usage(format!("unknown option `{s}`"))),
            Some(s) => Err(CliError::Usage(format!("unexpected argument `{s}`"))),
        }
    }
}
