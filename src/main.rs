//! The `graspd` command line: `serve`, `evaluate`, `search`, `batch`.
//!
//! `main` only dispatches. `evaluate` and `search` print one JSON response on
//! stdout, or `graspd: <pointer>: <message>` on stderr with exit status 2 and
//! nothing on stdout; any other failure exits 1.

mod batch;
mod cli;

use clap::Parser;
use cli::{Cli, Command, FileArgs};
use graspd::service::{self, Form, Limits, Service};
use std::io::{Read, Write};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Serve(args) => match serve(args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("graspd: {e:#}");
                ExitCode::from(1)
            }
        },
        Command::Evaluate(args) => one_shot(&args, Kind::Evaluate),
        Command::Search(args) => one_shot(&args, Kind::Search),
        Command::Batch(args) => match batch::run(&args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(f) => {
                eprintln!("graspd: {}", f.message);
                ExitCode::from(f.code)
            }
        },
    }
}

fn serve(args: cli::ServeArgs) -> anyhow::Result<()> {
    let config = args.into_config()?;
    // Held until the server stops: queued log lines get a moment to be written.
    let _logs = graspd::api::logs::init(config.json_logs, "graspd=info,tower_http=info");
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    rt.block_on(graspd::api::serve(config))
}

#[derive(Clone, Copy)]
enum Kind {
    Evaluate,
    Search,
}

/// Runs one request from a file or stdin; see the module docs for the exit codes.
fn one_shot(args: &FileArgs, kind: Kind) -> ExitCode {
    let mut bytes = Vec::new();
    let read = if args.file.as_os_str() == "-" {
        std::io::stdin().read_to_end(&mut bytes).map(|_| ())
    } else {
        std::fs::read(&args.file).map(|b| bytes = b)
    };
    if let Err(e) = read {
        eprintln!("graspd: cannot read {}: {e}", args.file.display());
        return ExitCode::from(2);
    }
    let form = if args.glb.is_some() {
        Form::Glb
    } else {
        Form::Json
    };
    let result = service::backend(args.store.as_deref(), args.data_dir.as_deref())
        // The command line spends the user's own CPU: no cost limit (`graspd serve`
        // has --max-request-cost).
        .and_then(|b| {
            Service::open_in(
                b,
                Limits {
                    max_request_cost: None,
                    ..Limits::default()
                },
            )
        })
        .and_then(|svc| match kind {
            Kind::Evaluate => service::evaluate_plan(&svc, &bytes)?.run(form),
            Kind::Search => service::search_run(&svc, &bytes, form).map(|o| o.answer),
        });
    match result {
        Ok(answer) => {
            if let (Some(path), Some(scene)) = (&args.glb, &answer.scene)
                && let Err(e) = std::fs::write(path, scene)
            {
                eprintln!("graspd: cannot write {}: {e}", path.display());
                return ExitCode::from(1);
            }
            let mut out = std::io::stdout().lock();
            // A closed pipe (`| head`) is not an error worth reporting.
            let _ = out
                .write_all(&answer.json)
                .and_then(|_| out.write_all(b"\n"));
            ExitCode::SUCCESS
        }
        Err(e) => {
            // An input error reads `<pointer>: <message>`, as its HTTP problem names it.
            eprintln!("graspd: {e}");
            ExitCode::from(exit_code(&e))
        }
    }
}

/// The exit status of a failed call: 2 for the input's fault, 1 for ours.
fn exit_code(e: &service::Error) -> u8 {
    use service::Error as E;
    match e {
        E::Request(_) | E::Load(_) | E::ObjectNotFound { .. } | E::HandNotFound { .. } => 2,
        E::SceneNotFound { .. } => 2,
        E::ReadOnly { .. } | E::JobNotFound { .. } | E::JobQueueFull { .. } => 2,
        E::TooCostly { .. } => 2,
        E::Corrupted { .. }
        | E::Unavailable { .. }
        | E::InsufficientStorage { .. }
        | E::Cancelled
        | E::Internal(_) => 1,
    }
}
