"""``bondstudio users``: accounts from the server's own command line (the first admin, teachers).

Works on the configured store, as ``bondstudio serve`` would open it: ``BONDSTUDIO_DATABASE_URL``
(SQLite or PostgreSQL), else the SQLite file in ``--data`` / ``BONDSTUDIO_DATA``. A password is
asked twice on a terminal (never shown, never an argument: arguments are visible to every user
of the machine in ``ps``), or read as one line from standard input with ``--password-stdin``.

    bondstudio users add --role teacher EMAIL [--name NAME] [--password-stdin]
    bondstudio users list
    bondstudio users passwd EMAIL [--password-stdin]   # also ends the account's sessions
    bondstudio users revoke EMAIL                      # ends every session of the account
    bondstudio users disable EMAIL [--enable]

Ending sessions is also published to the running servers (the message the API publishes,
``accounts.sessions.announce_ended``), so that the account's open sockets close at once: through
PostgreSQL when the store is PostgreSQL, through the relay of a running ``serve --workers N``
on SQLite (``services.broker.publish_from_outside``). With no broker to reach (one ``serve``
on SQLite) the servers find the sessions ended at their next check, within 5 s.
"""

from __future__ import annotations

import argparse
import getpass
import sys
from collections.abc import Callable
from typing import Any

from bondstudio.accounts.identity import ROLES
from bondstudio.accounts.sessions import announce_ended, revoke_user_sessions
from bondstudio.accounts.users import (
    Account,
    create_user,
    disable_user,
    find_by_email,
    list_users,
    migrate_accounts,
    set_password,
)
from bondstudio.services.broker import publish_from_outside
from bondstudio.services.problems import ApiError
from bondstudio.settings import Settings
from bondstudio.store import open_store
from bondstudio.store.tables import Tables


class Refused(Exception):
    """A problem to print (exit 2)."""


def _password(args: argparse.Namespace) -> str:
    if args.password_stdin:
        line = sys.stdin.readline()
        return line[:-1] if line.endswith("\n") else line
    if not sys.stdin.isatty():
        raise Refused("no terminal to ask the password on: pipe it in with --password-stdin")
    first = getpass.getpass("password (at least 10 characters): ")
    if getpass.getpass("the same again: ") != first:
        raise Refused("the two passwords differ")
    return first


def _account(tables: Tables, email: str) -> Account:
    account = find_by_email(tables, email)
    if account is None:
        raise Refused(f"no account has the e-mail {email!r}")
    return account


def cmd_add(tables: Tables, args: argparse.Namespace) -> int:
    user = create_user(tables, args.email, args.name or "", _password(args), args.role)
    print(f"added {user.role} {user.email} ({user.name}), id {user.id}")
    return 0


def cmd_list(tables: Tables, args: argparse.Namespace) -> int:
    del args
    accounts = list_users(tables)
    for a in accounts:
        state = f"disabled {a.disabled_at}" if a.disabled_at else "active"
        print(f"{a.id}\t{a.role}\t{a.email}\t{a.name}\t{state}")
    if not accounts:
        print("no accounts yet: bondstudio users add --role admin EMAIL")
    return 0


class _Servers:
    """The running servers' broker, as :func:`announce_ended` publishes to it (one message)."""

    def __init__(self, settings: Settings):
        self.settings = settings
        #: Where the message went ("PostgreSQL", "the relay"), or None.
        self.reached: str | None = None

    def publish(self, topic: str, message: dict[str, Any]) -> int:
        self.reached = publish_from_outside(self.settings, topic, message)
        return 0


def _end_sessions(tables: Tables, args: argparse.Namespace, account: Account, reason: str) -> str:
    """End every session of ``account`` and tell the running servers; what to print."""
    ended = revoke_user_sessions(tables, account.id)
    servers = _Servers(args.settings)
    announce_ended(servers, reason, user_id=account.id)
    if servers.reached:
        return f"{ended} session(s) ended; its open sockets were told through {servers.reached}"
    return f"{ended} session(s) ended; its open sockets close within 5 s (no broker to reach)"


def cmd_passwd(tables: Tables, args: argparse.Namespace) -> int:
    account = _account(tables, args.email)
    set_password(tables, account.id, _password(args))
    print(f"new password for {account.email}; " + _end_sessions(tables, args, account, "the password was changed"))
    return 0


def cmd_revoke(tables: Tables, args: argparse.Namespace) -> int:
    account = _account(tables, args.email)
    print(
        f"{account.email}: " + _end_sessions(tables, args, account, "the account's sessions were ended on the server")
    )
    return 0


def cmd_disable(tables: Tables, args: argparse.Namespace) -> int:
    account = _account(tables, args.email)
    disable_user(tables, account.id, not args.enable)
    if args.enable:
        print(f"{account.email} may sign in again")
    else:
        print(f"{account.email} disabled; " + _end_sessions(tables, args, account, "the account was disabled"))
    return 0


def run(args: argparse.Namespace) -> int:
    settings = Settings.from_env().with_(data_dir=args.data)
    store = open_store(settings.store_url)
    args.settings = settings
    try:
        migrate_accounts(store.tables)
        return args.users_func(store.tables, args)
    except ApiError as exc:
        for p in exc.problems:
            print(f"bondstudio users: {p.message}" + (f" ({p.field})" if p.field else ""), file=sys.stderr)
        return 2
    except Refused as exc:
        print(f"bondstudio users: {exc}", file=sys.stderr)
        return 2
    finally:
        store.close()


def add_parser(sub: Any, run_: Callable[[argparse.Namespace], int] = run) -> None:
    """The ``users`` subcommand, on the ``bondstudio`` parser's subparsers."""
    users = sub.add_parser("users", help="accounts: add, list, passwd, revoke, disable")
    users.add_argument("--data", default=None, help="folder of the database (default: BONDSTUDIO_DATA or ./data)")
    commands = users.add_subparsers(dest="users_command", required=True)

    def email_command(name: str, help_: str, func: Callable[[Tables, argparse.Namespace], int]) -> Any:
        p = commands.add_parser(name, help=help_)
        p.add_argument("email")
        p.set_defaults(users_func=func)
        return p

    add = email_command("add", "add an account (asks its password)", cmd_add)
    add.add_argument("--role", choices=ROLES, default="student")
    add.add_argument("--name", default=None, help="shown to others (default: the e-mail's name)")
    add.add_argument("--password-stdin", action="store_true", help="read the password from standard input")
    listing = commands.add_parser("list", help="every account: id, role, e-mail, name, state")
    listing.set_defaults(users_func=cmd_list)
    passwd = email_command("passwd", "set a new password (ends the account's sessions)", cmd_passwd)
    passwd.add_argument("--password-stdin", action="store_true", help="read the password from standard input")
    email_command("revoke", "end every session of an account", cmd_revoke)
    disable = email_command("disable", "disable an account (its sessions end)", cmd_disable)
    disable.add_argument("--enable", action="store_true", help="enable it again instead")
    users.set_defaults(func=run_)


__all__ = ["add_parser", "run"]
