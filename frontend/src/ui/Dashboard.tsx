import { useEffect, useState } from "react";
import { classesApi, dashboardSocketUrl, type DashboardMessage } from "../api/classes";
import type { ClassDashboard, ExerciseProgress, StudentProgress } from "../api/wire";
import { Dialog } from "./Dialog";
import "./classes.css";

type Live = "connecting" | "live" | "offline";

/**
 * The teacher's dashboard of a class, live: a table of students by exercises, each cell done,
 * stuck (on which bond, with the checker's reason) or not started, with attempts and time; under
 * each exercise the most common wrong stroke. The whole dashboard comes on the class's socket on
 * connecting and again after each submission (the socket reconnects by itself); every name,
 * title and reason is shown as text.
 */
export function Dashboard({ classId, name, onClose }: { classId: string; name: string; onClose: () => void }) {
  const [board, setBoard] = useState<ClassDashboard | null>(null);
  const [live, setLive] = useState<Live>("connecting");
  const [error, setError] = useState<string | null>(null);
  const [changes, setChanges] = useState(0);

  useEffect(() => {
    let socket: WebSocket | null = null;
    let retry: ReturnType<typeof setTimeout> | undefined;
    let closed = false;
    let wait = 1000;
    classesApi.dashboard(classId).then(
      (b) => !closed && setBoard((cur) => cur ?? b),
      (e: unknown) => !closed && setError((e as Error).message),
    );
    const connect = () => {
      if (closed || typeof WebSocket === "undefined") return;
      setLive("connecting");
      const ws = new WebSocket(dashboardSocketUrl(classId));
      socket = ws;
      ws.onopen = () => {
        wait = 1000;
        setLive("live");
      };
      ws.onmessage = (ev) => {
        try {
          const m = JSON.parse(String(ev.data)) as DashboardMessage;
          if (m.dashboard) setBoard(m.dashboard);
          if (m.type === "change") setChanges((n) => n + 1);
        } catch {
          /* not a message of ours */
        }
      };
      ws.onclose = () => {
        if (closed) return;
        setLive("offline");
        retry = setTimeout(connect, wait);
        wait = Math.min(wait * 2, 15000);
      };
    };
    connect();
    return () => {
      closed = true;
      clearTimeout(retry);
      socket?.close();
    };
  }, [classId]);

  return (
    <Dialog
      label={`Dashboard of ${name}`}
      title={
        <>
          Dashboard: <span data-testid="dashboard-class">{name}</span>
        </>
      }
      className="bs-dashboard"
      testId="dashboard"
      data={{ changes }}
      aside={
        <span className={`bs-live ${live}`} data-testid="dashboard-live" data-state={live} title={live === "live" ? "Updates as students check" : "Reconnecting…"}>
          {live === "live" ? "● live" : live === "connecting" ? "connecting…" : "offline, reconnecting…"}
        </span>
      }
      onClose={onClose}
    >
      {error && <p className="bs-error">{error}</p>}
      {board && board.exercises.length === 0 && <p className="bs-muted">No exercise assigned to this class yet.</p>}
      {board && board.exercises.length > 0 && board.students === 0 && <p className="bs-muted">No student has joined yet: give them the join code.</p>}
      {board && board.exercises.length > 0 && <DashboardTable board={board} />}
    </Dialog>
  );
}

function minutes(seconds: number | null | undefined): string {
  if (seconds === null || seconds === undefined) return "";
  if (seconds < 60) return `${Math.round(seconds)} s`;
  return `${Math.floor(seconds / 60)} min ${Math.round(seconds % 60)} s`;
}

function Cell({ p }: { p: StudentProgress }) {
  const tries = p.attempts === 1 ? "1 check" : `${p.attempts} checks`;
  if (p.status === "done")
    return (
      <td className="bs-cell done" data-testid="progress" data-status="done" data-student={p.student_id}>
        <b>done</b>
        <span className="bs-muted">
          {tries}, {minutes(p.seconds)}
        </span>
      </td>
    );
  if (p.status === "stuck")
    return (
      <td className="bs-cell stuck" data-testid="progress" data-status="stuck" data-student={p.student_id} data-bond={p.bond ?? ""}>
        <b>stuck on {p.bond}</b>
        <span className="bs-reason">{p.reason}</span>
        <span className="bs-muted">
          {p.correct ?? 0} of {p.total ?? 0} right · {tries}, {minutes(p.seconds)}
        </span>
      </td>
    );
  return (
    <td className="bs-cell not-started" data-testid="progress" data-status="not-started" data-student={p.student_id}>
      <span className="bs-muted">not started</span>
    </td>
  );
}

function ExerciseHead({ ex }: { ex: ExerciseProgress }) {
  const w = ex.common_wrong;
  return (
    <th scope="col" data-testid="exercise-column" data-assignment={ex.assignment_id}>
      <div className="bs-ex-title">{ex.title}</div>
      <div className="bs-muted bs-ex-counts" data-testid="exercise-counts" data-done={ex.done} data-stuck={ex.stuck}>
        {ex.done} done · {ex.stuck} stuck · {ex.not_started} not started
      </div>
      {w && (
        <div className="bs-common-wrong" data-testid="common-wrong" data-bond={w.bond} data-students={w.students}>
          Most common wrong stroke: <b>{w.bond}</b> at its {w.given} end ({w.students === 1 ? "1 student" : `${w.students} students`}): <span className="bs-reason">{w.reason}</span>
        </div>
      )}
    </th>
  );
}

function DashboardTable({ board }: { board: ClassDashboard }) {
  // Rows: every student of the class (each exercise lists them in the same order).
  const students = board.exercises[0]?.students ?? [];
  const byExercise = board.exercises.map((ex) => new Map(ex.students.map((s) => [s.student_id, s])));
  return (
    <div className="bs-dashboard-scroll">
      <table className="bs-dashboard-table" data-testid="dashboard-table">
        <thead>
          <tr>
            <th scope="col">Student</th>
            {board.exercises.map((ex) => (
              <ExerciseHead key={ex.assignment_id} ex={ex} />
            ))}
          </tr>
        </thead>
        <tbody>
          {students.map((s) => (
            <tr key={s.student_id} data-testid="dashboard-row" data-student={s.student_id}>
              <th scope="row" className="bs-student">
                {s.name}
              </th>
              {board.exercises.map((ex, i) => {
                const p = byExercise[i].get(s.student_id);
                return p ? <Cell key={ex.assignment_id} p={p} /> : <td key={ex.assignment_id} />;
              })}
            </tr>
          ))}
        </tbody>
      </table>
    </div>
  );
}
