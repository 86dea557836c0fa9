//! `owc-fuzz`: the driver (docs/FUZZING.md).
//!
//! `owc-fuzz run TARGET --seconds N` supervises: it starts a worker process under an
//! address-space limit (`ulimit -v`), reads from it each input before it runs, and when the
//! worker dies (an abort, an allocation failure under the limit, a stack overflow) saves the
//! input that killed it and starts a fresh worker with the next seed. The worker mutates the
//! corpus, runs each input on a worker thread under `catch_unwind` with a time limit, saves
//! panics as crashes and exits on a hang after saving it. `owc-fuzz replay TARGET FILE…`
//! reruns saved inputs.

use std::collections::HashSet;
use std::io::{BufWriter, Read, Write};
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::sync::mpsc;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use clap::{Args, Parser, Subcommand};
use owc_fuzz::mutate::mutate;
use owc_fuzz::targets::{longest_digit_run, outcome_class, Outcome, Target, LONGEST_DIGIT_RUN};
use owc_fuzz::{workspace, Rng};

/// Exit code of a worker that saved a hanging input and stopped.
const HANG_EXIT_CODE: i32 = 3;
/// Largest input kept in the working corpus.
const LARGEST_CORPUS_INPUT_BYTES: usize = 256 << 10;
/// Most inputs in the working corpus.
const LARGEST_CORPUS: usize = 2000;
/// Most saved inputs per class of crash or finding.
const SAVED_PER_CLASS: usize = 3;

/// Mutation fuzzing of the owc case checker and table parser.
#[derive(Debug, Parser)]
#[command(name = "owc-fuzz")]
struct Cli {
    #[command(subcommand)]
    command: Action,
}

#[derive(Debug, Subcommand)]
enum Action {
    /// Fuzz one target for a time (or a number of inputs); exits 1 if anything crashed.
    Run(RunArgs),
    /// Rerun saved inputs through a target; exits 1 if any panics.
    Replay {
        /// The target.
        #[arg(value_enum)]
        target: Target,
        /// Input files.
        files: Vec<PathBuf>,
    },
    /// (internal) The worker process of `run`.
    #[command(hide = true)]
    Worker(RunArgs),
}

#[derive(Debug, Clone, Args)]
struct RunArgs {
    /// The target.
    #[arg(value_enum)]
    target: Target,
    /// Wall-clock budget, s.
    #[arg(long, default_value_t = 60.0)]
    seconds: f64,
    /// Stop after this many inputs (default: only the time budget).
    #[arg(long)]
    inputs: Option<u64>,
    /// Seed of the mutations: the same seed gives the same sequence of inputs.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Seed corpus [default: fuzz/corpus/<target>].
    #[arg(long)]
    corpus: Option<PathBuf>,
    /// Where crashing inputs are saved.
    #[arg(long, default_value_os_t = workspace().join("fuzz/crashes"))]
    crashes: PathBuf,
    /// Where inputs are saved whose message breaks a soft rule (a number printed in full).
    #[arg(long, default_value_os_t = workspace().join("fuzz/findings"))]
    findings: PathBuf,
    /// Time limit of one input, s: beyond it the input is saved as a hang.
    #[arg(long, default_value_t = 10.0)]
    input_seconds: f64,
    /// Address-space limit of the worker process, MiB (0: none).
    #[arg(long, default_value_t = 4096)]
    memory_mib: u64,
}

impl RunArgs {
    fn corpus_dir(&self) -> PathBuf {
        self.corpus
            .clone()
            .unwrap_or_else(|| workspace().join("fuzz/corpus").join(self.target.name()))
    }
}

/// Totals of a run, over all workers.
#[derive(Debug, Default, Clone, Copy)]
struct Totals {
    inputs: u64,
    accepted: u64,
    classes: u64,
    crashes: u64,
    findings: u64,
}

impl Totals {
    fn encode(&self) -> String {
        format!(
            "{} {} {} {} {}",
            self.inputs, self.accepted, self.classes, self.crashes, self.findings
        )
    }

    fn decode(text: &str) -> Option<Totals> {
        let v: Vec<u64> = text.split(' ').map(str::parse).collect::<Result<_, _>>().ok()?;
        let [inputs, accepted, classes, crashes, findings] = <[u64; 5]>::try_from(v).ok()?;
        Some(Totals {
            inputs,
            accepted,
            classes,
            crashes,
            findings,
        })
    }

    fn add(&mut self, other: Totals) {
        self.inputs += other.inputs;
        self.accepted += other.accepted;
        self.classes = self.classes.max(other.classes);
        self.crashes += other.crashes;
        self.findings += other.findings;
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Action::Run(args) => supervise(&args),
        Action::Worker(args) => work(&args),
        Action::Replay { target, files } => replay(target, &files),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(message) => {
            eprintln!("owc-fuzz: {message}");
            ExitCode::from(2)
        }
    }
}

/// FNV-1a of the bytes, for file names of saved inputs.
fn fingerprint(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Saves an input and what happened to it: `<dir>/<target>-<kind>-<hash>.<ext>` and `.txt`.
fn save(dir: &Path, target: Target, kind: &str, input: &[u8], what: &str) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let stem = format!("{}-{kind}-{:016x}", target.name(), fingerprint(input));
    let path = dir.join(format!("{stem}.{}", target.extension()));
    std::fs::write(&path, input).map_err(|e| format!("{}: {e}", path.display()))?;
    std::fs::write(dir.join(format!("{stem}.txt")), format!("{what}\n"))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

fn supervise(args: &RunArgs) -> Result<u8, String> {
    let start = Instant::now();
    let exe = std::env::current_exe().map_err(|e| format!("own executable: {e}"))?;
    let mut totals = Totals::default();
    let mut restarts = 0u64;
    loop {
        let remaining = args.seconds - start.elapsed().as_secs_f64();
        let inputs_left = args.inputs.map(|n| n.saturating_sub(totals.inputs));
        if remaining <= 0.0 || inputs_left == Some(0) {
            break;
        }
        let mut worker_args: Vec<String> = vec![
            "worker".into(),
            args.target.name().into(),
            "--seconds".into(),
            remaining.to_string(),
            "--seed".into(),
            args.seed.wrapping_add(restarts).to_string(),
            "--corpus".into(),
            args.corpus_dir().display().to_string(),
            "--crashes".into(),
            args.crashes.display().to_string(),
            "--findings".into(),
            args.findings.display().to_string(),
            "--input-seconds".into(),
            args.input_seconds.to_string(),
        ];
        if let Some(n) = inputs_left {
            worker_args.extend(["--inputs".into(), n.to_string()]);
        }
        let mut command = if args.memory_mib > 0 {
            let mut c = Command::new("sh");
            c.arg("-c")
                .arg(format!("ulimit -v {} && exec \"$0\" \"$@\"", args.memory_mib * 1024))
                .arg(&exe);
            c
        } else {
            Command::new(&exe)
        };
        let mut child = command
            .args(&worker_args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start a worker: {e}"))?;
        let mut stdout = child.stdout.take().ok_or("no worker stdout")?;
        let mut last_input: Option<Vec<u8>> = None;
        // True between an input's frame and its outcome: a death then is the target's.
        let mut in_target = false;
        let mut worker_totals = Totals::default();
        while let Some((tag, payload)) = read_frame(&mut stdout) {
            match tag {
                b'I' => {
                    last_input = Some(payload);
                    in_target = true;
                }
                b'D' => in_target = false,
                b'S' => {
                    worker_totals =
                        Totals::decode(&String::from_utf8_lossy(&payload)).ok_or("bad worker statistics")?;
                }
                _ => return Err(format!("bad frame tag {tag}")),
            }
        }
        let status = child.wait().map_err(|e| format!("worker: {e}"))?;
        totals.add(worker_totals);
        match status.code() {
            Some(0) => {}
            Some(HANG_EXIT_CODE) => {
                totals.crashes += 1;
                restarts += 1;
            }
            _ if !in_target => {
                return Err(format!(
                    "the worker process died ({status}) outside the target, in the driver itself"
                ));
            }
            _ => {
                let what = format!(
                    "the worker process died ({status}) on this input (memory limit {} MiB)",
                    args.memory_mib
                );
                match &last_input {
                    Some(input) => {
                        let path = save(&args.crashes, args.target, "abort", input, &what)?;
                        eprintln!("owc-fuzz: {what}; saved {}", path.display());
                        totals.inputs += 1;
                    }
                    None => return Err(format!("the worker died before running any input ({status})")),
                }
                totals.crashes += 1;
                restarts += 1;
            }
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "owc-fuzz {}: {} inputs in {seconds:.1} s ({:.0} inputs/s), {} accepted, {} outcome classes, {} crashes, {} findings, {} worker restarts",
        args.target.name(),
        totals.inputs,
        totals.inputs as f64 / seconds,
        totals.accepted,
        totals.classes,
        totals.crashes,
        totals.findings,
        restarts
    );
    Ok(if totals.crashes > 0 { 1 } else { 0 })
}

fn read_frame(reader: &mut impl Read) -> Option<(u8, Vec<u8>)> {
    let mut head = [0u8; 5];
    reader.read_exact(&mut head).ok()?;
    let length = u32::from_le_bytes([head[1], head[2], head[3], head[4]]) as usize;
    let mut payload = vec![0u8; length];
    reader.read_exact(&mut payload).ok()?;
    Some((head[0], payload))
}

fn write_frame(writer: &mut impl Write, tag: u8, payload: &[u8]) -> Result<(), String> {
    let length = u32::try_from(payload.len()).map_err(|_| "frame too long")?;
    writer.write_all(&[tag]).map_err(|e| e.to_string())?;
    writer.write_all(&length.to_le_bytes()).map_err(|e| e.to_string())?;
    writer.write_all(payload).map_err(|e| e.to_string())?;
    writer.flush().map_err(|e| e.to_string())
}

/// The message of the last panic, with its location (set by the hook, read after the unwind).
static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);

fn record_panics() {
    panic::set_hook(Box::new(|info| {
        let message = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".into());
        let location = info
            .location()
            .map(|l| format!("{}:{}", l.file(), l.line()))
            .unwrap_or_default();
        if let Ok(mut last) = LAST_PANIC.lock() {
            *last = Some(format!("panicked at {location}: {message}"));
        }
    }));
}

fn run_caught(target: Target, input: &str) -> Result<Outcome, String> {
    panic::catch_unwind(AssertUnwindSafe(|| target.run(input))).map_err(|_| {
        LAST_PANIC
            .lock()
            .ok()
            .and_then(|mut m| m.take())
            .unwrap_or_else(|| "panicked".into())
    })
}

fn load_corpus(dir: &Path, target: Target) -> Result<Vec<String>, String> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == target.extension()))
        .collect();
    files.sort();
    let corpus: Vec<String> = files
        .iter()
        .map(|p| std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display())))
        .collect::<Result<_, _>>()?;
    if corpus.is_empty() {
        return Err(format!("{}: no .{} seed inputs", dir.display(), target.extension()));
    }
    Ok(corpus)
}

fn work(args: &RunArgs) -> Result<u8, String> {
    let deadline = Instant::now() + Duration::from_secs_f64(args.seconds.max(0.0));
    let input_limit = Duration::from_secs_f64(args.input_seconds);
    let mut corpus = load_corpus(&args.corpus_dir(), args.target)?;
    let mut rng = Rng::new(args.seed);
    let mut classes: HashSet<String> = HashSet::new();
    let mut saved: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    let mut totals = Totals::default();
    let mut out = BufWriter::new(std::io::stdout().lock());

    record_panics();
    let target = args.target;
    let (to_worker, inputs) = mpsc::channel::<String>();
    let (to_driver, outcomes) = mpsc::channel::<Result<Outcome, String>>();
    std::thread::Builder::new()
        .name("target".into())
        .stack_size(64 << 20)
        .spawn(move || {
            for input in inputs {
                if to_driver.send(run_caught(target, &input)).is_err() {
                    break;
                }
            }
        })
        .map_err(|e| format!("cannot start the target thread: {e}"))?;

    while Instant::now() < deadline && args.inputs.is_none_or(|n| totals.inputs < n) {
        let seed_input = rng.below(corpus.len());
        let (input, _operators) = mutate(&mut rng, &corpus[seed_input], &corpus);
        write_frame(&mut out, b'I', input.as_bytes())?;
        to_worker.send(input.clone()).map_err(|_| "the target thread stopped")?;
        totals.inputs += 1;
        let outcome = outcomes.recv_timeout(input_limit);
        if outcome.is_ok() {
            write_frame(&mut out, b'D', &[])?;
        }
        match outcome {
            Ok(Ok(outcome)) => {
                if matches!(outcome, Outcome::Accepted(_)) {
                    totals.accepted += 1;
                }
                if let Outcome::Rejected(message) = &outcome {
                    if invented_nan(message, &input) {
                        let class = format!("nan {}", outcome_class(&outcome));
                        let count = saved.entry(class).or_default();
                        if *count < SAVED_PER_CLASS {
                            *count += 1;
                            totals.findings += 1;
                            let what = format!("a NaN in the message that the input does not hold:\n{message}");
                            save(&args.findings, target, "invented-nan", input.as_bytes(), &what)?;
                        }
                    }
                    if printed_in_full(message, &input) {
                        let class = format!("finding {}", outcome_class(&outcome));
                        let count = saved.entry(class).or_default();
                        if *count < SAVED_PER_CLASS {
                            *count += 1;
                            totals.findings += 1;
                            let what = format!("a number printed in full in the message:\n{message}");
                            save(&args.findings, target, "long-number", input.as_bytes(), &what)?;
                        }
                    }
                }
                if classes.insert(outcome_class(&outcome))
                    && input.len() <= LARGEST_CORPUS_INPUT_BYTES
                    && corpus.len() < LARGEST_CORPUS
                {
                    corpus.push(input);
                }
            }
            Ok(Err(panic_message)) => {
                let class = format!("panic {}", outcome_class(&Outcome::Rejected(panic_message.clone())));
                let count = saved.entry(class).or_default();
                if *count < SAVED_PER_CLASS {
                    *count += 1;
                    let path = save(&args.crashes, target, "panic", input.as_bytes(), &panic_message)?;
                    eprintln!("owc-fuzz: {panic_message}; saved {}", path.display());
                }
                totals.crashes += 1;
            }
            Err(_) => {
                let what = format!("no outcome within {} s (a hang)", args.input_seconds);
                let path = save(&args.crashes, target, "hang", input.as_bytes(), &what)?;
                eprintln!("owc-fuzz: {what}; saved {}", path.display());
                totals.classes = classes.len() as u64;
                write_frame(&mut out, b'S', totals.encode().as_bytes())?;
                std::process::exit(HANG_EXIT_CODE);
            }
        }
    }
    totals.classes = classes.len() as u64;
    write_frame(&mut out, b'S', totals.encode().as_bytes())?;
    Ok(0)
}

/// True when `message` holds a run of more than [`LONGEST_DIGIT_RUN`] digits that owc printed
/// itself: a run that is not in the input (a parser quoting the input's own text is fine).
fn printed_in_full(message: &str, input: &str) -> bool {
    longest_digit_run(message) > LONGEST_DIGIT_RUN
        && message
            .split(|c: char| !c.is_ascii_digit())
            .filter(|run| run.len() > LONGEST_DIGIT_RUN)
            .any(|run| !input.contains(run))
}

/// True when `message` reports a NaN that the input never wrote (no `nan` in it): a value made
/// up by the checker, such as a missing array element read as NaN.
fn invented_nan(message: &str, input: &str) -> bool {
    message.contains("NaN") && !input.to_ascii_lowercase().contains("nan")
}

fn replay(target: Target, files: &[PathBuf]) -> Result<u8, String> {
    record_panics();
    let mut panics = 0;
    for file in files {
        let bytes = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
        let input = String::from_utf8_lossy(&bytes);
        match run_caught(target, &input) {
            Ok(Outcome::Accepted(shape)) => println!("{}: accepted ({shape})", file.display()),
            Ok(Outcome::Rejected(message)) => println!("{}: rejected: {message}", file.display()),
            Err(message) => {
                panics += 1;
                println!("{}: PANIC: {message}", file.display());
            }
        }
    }
    Ok(if panics > 0 { 1 } else { 0 })
}
