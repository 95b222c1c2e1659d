/**
 * Classes: a teacher's classes and join codes, assignments, submissions and the live dashboard
 * (`/api/classes`, `/api/assignments`; backend/bondstudio/api/routers/classes.py). Every change
 * goes through client.ts's `request`, which carries the session's CSRF token.
 */

import type { ModelDocument } from "../core/document";
import { request } from "./client";
import type { Assignment, AssignmentOpened, ClassDashboard, ClassMember, SchoolClass, Submission } from "./wire";

const enc = encodeURIComponent;

/** Who is signed in (`/api/auth/me`): only what the class view needs. */
export interface Me {
  auth: boolean;
  user: { id: string; email: string; name: string; role: string } | null;
}

export type AssignmentKind = "model" | "exercise";

export const classesApi = {
  me: () => request<Me>("GET", "/api/auth/me"),
  list: () => request<{ classes: SchoolClass[] }>("GET", "/api/classes").then((r) => r.classes),
  create: (name: string) => request<SchoolClass>("POST", "/api/classes", { name }),
  renewCode: (classId: string) => request<SchoolClass>("POST", `/api/classes/${enc(classId)}/join-code`),
  /** Join with a code: signed in; or, not signed in, as a new student account (signed in by the answer). */
  join: (code: string, account?: { email: string; name: string; password: string }) =>
    request<SchoolClass>("POST", "/api/classes/join", { code, ...(account ?? {}) }),
  members: (classId: string) => request<{ members: ClassMember[] }>("GET", `/api/classes/${enc(classId)}/members`).then((r) => r.members),
  assignments: (classId: string) =>
    request<{ assignments: Assignment[] }>("GET", `/api/classes/${enc(classId)}/assignments`).then((r) => r.assignments),
  assign: (classId: string, body: { model_id: string; revision?: number; kind: AssignmentKind; title: string }) =>
    request<Assignment>("POST", `/api/classes/${enc(classId)}/assignments`, body),
  open: (assignmentId: string) => request<AssignmentOpened>("GET", `/api/assignments/${enc(assignmentId)}`),
  submit: (assignmentId: string, strokes: Record<string, "from" | "to" | null>, seconds: number) =>
    request<Submission>("POST", `/api/assignments/${enc(assignmentId)}/submissions`, { strokes, seconds }),
  dashboard: (classId: string) => request<ClassDashboard>("GET", `/api/classes/${enc(classId)}/dashboard`),
};

/** A message of the dashboard's socket: the whole dashboard, on connecting and after each change. */
export interface DashboardMessage {
  type: "snapshot" | "change";
  dashboard: ClassDashboard;
  change?: { type: string; student_id?: string; assignment_id?: string };
}

/** The dashboard's socket URL on this page's own origin. */
export function dashboardSocketUrl(classId: string, location: Pick<Location, "protocol" | "host"> = window.location): string {
  const scheme = location.protocol === "https:" ? "wss:" : "ws:";
  return `${scheme}//${location.host}/api/classes/${enc(classId)}/dashboard/live`;
}

/** The document of an opened assignment (the editor reads it with core/convert's readDocument). */
export type AssignedDocument = ModelDocument;
