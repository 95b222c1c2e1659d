/** The classroom endpoints: fixes for causal problems, and checking strokes placed by hand. */

import type { Fix } from "../core/classroom";
import type { ModelDocument } from "../core/document";
import { ApiError, problemsOf } from "./client";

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

async function post<T>(path: string, body: unknown): Promise<T> {
  const res = await fetch(path, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  const text = await res.text();
  let data: unknown;
  try {
    data = text ? JSON.parse(text) : undefined;
  } catch {
    data = undefined;
  }
  if (!res.ok) throw new ApiError(res.status, problemsOf(data, res.status, text));
  return data as T;
}

export const classroomApi = {
  fixes: (model: ModelDocument) => post<{ fixes: Fix[] }>("/api/classroom/fixes", { model }).then((r) => r.fixes),
  check: (model: ModelDocument, strokes: Record<string, "from" | "to" | null>) =>
    post<CheckResult>("/api/classroom/check", { model, strokes }),
};
