// @vitest-environment jsdom
import { act, cleanup, render, screen } from "@testing-library/react";
import { afterEach, beforeEach, describe, expect, it, vi } from "vitest";
import type { DashboardMessage } from "../api/classes";
import type { ClassDashboard } from "../api/wire";
import { openedAssignment, secondsSince, setOpenedAssignment } from "../core/assignment";
import { EditorStore } from "../core/store";
import { Dashboard } from "./Dashboard";

const HOSTILE = '<img src=x onerror="alert(1)">';

function board(status: "stuck" | "done"): ClassDashboard {
  return {
    class_id: "c1",
    students: 2,
    exercises: [
      {
        assignment_id: "a1",
        title: `Tube ${HOSTILE}`,
        model_id: "m1",
        revision: 1,
        done: status === "done" ? 1 : 0,
        stuck: status === "stuck" ? 1 : 0,
        not_started: 1,
        common_wrong: status === "stuck" ? { bond: "b3", given: "to", reason: `because ${HOSTILE}`, students: 1 } : null,
        students: [
          {
            student_id: "s1",
            name: HOSTILE,
            status,
            bond: status === "stuck" ? "b3" : null,
            given: status === "stuck" ? "to" : null,
            reason: status === "stuck" ? "you gave 1-junction wA its flow from b2" : null,
            attempts: status === "stuck" ? 1 : 2,
            seconds: status === "stuck" ? 42 : 95,
            correct: status === "stuck" ? 6 : 7,
            total: 7,
            last_at: "2026-12-25T03:00:00Z",
          },
          { student_id: "s2", name: "Bob", status: "not-started", bond: null, given: null, reason: null, attempts: 0, seconds: null, correct: null, total: null, last_at: null },
        ],
      },
    ],
  };
}

class FakeSocket {
  static made: FakeSocket[] = [];
  onopen: (() => void) | null = null;
  onmessage: ((e: { data: string }) => void) | null = null;
  onclose: (() => void) | null = null;
  closed = false;
  constructor(readonly url: string) {
    FakeSocket.made.push(this);
  }
  close() {
    this.closed = true;
  }
  push(m: DashboardMessage) {
    this.onmessage?.({ data: JSON.stringify(m) });
  }
}

beforeEach(() => {
  FakeSocket.made = [];
  vi.stubGlobal("WebSocket", FakeSocket);
  vi.stubGlobal(
    "fetch",
    vi.fn(async () => new Response(JSON.stringify(board("stuck")), { status: 200, headers: { "Content-Type": "application/json" } })),
  );
});
afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe("Dashboard", () => {
  it("shows each student's progress from the socket, live, and every name, title and reason as text", async () => {
    const { container, unmount } = render(<Dashboard classId="c1" name={`Class ${HOSTILE}`} onClose={() => {}} />);
    const [ws] = FakeSocket.made;
    expect(ws.url).toMatch(/\/api\/classes\/c1\/dashboard\/live$/);
    act(() => {
      ws.onopen?.();
      ws.push({ type: "snapshot", dashboard: board("stuck") });
    });
    expect(screen.getByTestId("dashboard-live").dataset.state).toBe("live");
    const cell = container.querySelector('[data-testid="progress"][data-student="s1"]') as HTMLElement;
    expect(cell.dataset.status).toBe("stuck");
    expect(cell.dataset.bond).toBe("b3");
    expect(cell.textContent).toContain("stuck on b3");
    expect(cell.textContent).toContain("you gave 1-junction wA its flow from b2");
    expect(cell.textContent).toContain("42 s");
    expect((container.querySelector('[data-student="s2"][data-testid="progress"]') as HTMLElement).dataset.status).toBe("not-started");
    const common = screen.getByTestId("common-wrong");
    expect(common.dataset.bond).toBe("b3");
    expect(common.textContent).toContain(`because ${HOSTILE}`);
    // hostile text is text: no element made from it anywhere
    expect(container.querySelector("img")).toBeNull();
    expect(screen.getByTestId("dashboard-class").textContent).toBe(`Class ${HOSTILE}`);
    expect(container.textContent).toContain(HOSTILE);

    act(() => ws.push({ type: "change", change: { type: "submission", student_id: "s1" }, dashboard: board("done") }));
    expect((container.querySelector('[data-testid="progress"][data-student="s1"]') as HTMLElement).dataset.status).toBe("done");
    expect(screen.getByTestId("dashboard").dataset.changes).toBe("1");
    expect(screen.queryByTestId("common-wrong")).toBeNull();
    unmount();
    expect(ws.closed).toBe(true);
  });

  it("reconnects when the socket closes", () => {
    vi.useFakeTimers();
    try {
      const { unmount } = render(<Dashboard classId="c1" name="C" onClose={() => {}} />);
      act(() => FakeSocket.made[0].onclose?.());
      expect(screen.getByTestId("dashboard-live").dataset.state).toBe("offline");
      act(() => {
        vi.advanceTimersByTime(1100);
      });
      expect(FakeSocket.made).toHaveLength(2);
      unmount();
    } finally {
      vi.useRealTimers();
    }
  });
});

describe("the opened assignment", () => {
  it("holds while its document is loaded, and ends when another one is", () => {
    const s = new EditorStore();
    s.load(s.getState().doc);
    const a = setOpenedAssignment(s, { id: "a1", classId: "c1", kind: "exercise", title: "T", openedAt: 1000 });
    expect(openedAssignment(s)).toEqual(a);
    expect(secondsSince(a, 43_500)).toBe(42.5);
    expect(secondsSince(a, 0)).toBe(0);
    s.load(s.getState().doc); // another model opened
    expect(openedAssignment(s)).toBeNull();
    expect(openedAssignment(new EditorStore())).toBeNull();
  });
});
