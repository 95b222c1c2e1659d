/** The classroom endpoints: fixes for causal problems, and checking strokes placed by hand. */

import type { Fix } from "../core/classroom";
import type { ModelDocument } from "../core/document";
import { request } from "./client";

export interface StrokeCheck {
  bond: string;
  given: "from" | "to" | null;
  expected: "from" | "to" | null;
  correct: boolean;
  reason: string;
}

export interface CheckResult {
  checks: StrokeCheck[];
  correct: number;
  total: number;
}

const post = <T>(path: string, body: unknown): Promise<T> => request<T>("POST", path, body);

export const classroomApi = {
  fixes: (model: ModelDocument) => post<{ fixes: Fix[] }>("/api/classroom/fixes", { model }).then((r) => r.fixes),
  check: (model: ModelDocument, strokes: Record<string, "from" | "to" | null>) =>
    post<CheckResult>("/api/classroom/check", { model, strokes }),
};
