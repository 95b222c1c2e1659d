/** The classroom endpoints: fixes for causal problems, and checking strokes placed by hand. */

import type { ModelDocument } from "../core/document";
import { request } from "./client";
import type { AssignmentsResult, CheckResult, Fix } from "./wire";

const post = <T>(path: string, body: unknown): Promise<T> => request<T>("POST", path, body);

export const classroomApi = {
  fixes: (model: ModelDocument) => post<{ fixes: Fix[] }>("/api/classroom/fixes", { model }).then((r) => r.fixes),
  check: (model: ModelDocument, strokes: Record<string, "from" | "to" | null>) =>
    post<CheckResult>("/api/classroom/check", { model, strokes }),
  /** The valid causal assignments (SCAP's first), each with its equations and overrides. */
  assignments: (model: ModelDocument, limit = 64) =>
    post<AssignmentsResult>("/api/classroom/assignments", { model, limit }),
};
