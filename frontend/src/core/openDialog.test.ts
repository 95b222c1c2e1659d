/** The Open dialog's list: saved models first, then the library, narrowed by the search words. */
import { describe, expect, it } from "vitest";
import type { LibraryEntry, SavedModelInfo } from "../api/wire";
import { foldText, matchesWords, openEntries, searchWords } from "./openDialog";

const sketch = { nodes: [], bonds: [], more: false };
const lib = (name: string, title: string, description: string): LibraryEntry => ({ name, title, description, elements: 3, bonds: 2, parameters: 1, sketch });
const saved = (id: string, name: string): SavedModelInfo => ({ id, name, created_at: "2026-01-01T00:00:00Z", updated_at: "2026-01-02T00:00:00Z", revision: 1 });

const LIBRARY = [
  lib("active_prosthesis", "Active prosthesis", "A motor drives the finger through a string."),
  lib("string_tube_unlike", "String-tube (unlike)", "The paper's string-tube model, Fig. 7."),
  lib("rigid_body", "Rigid body", "A pendulum as a RigidBody module."),
];
const SAVED = [saved("a1", "My prosthesis, tuned"), saved("b2", "__proto__"), saved("c3", "Ressort é (1)")];

const keys = (q: string) => openEntries(SAVED, LIBRARY, q).map((e) => e.key);

describe("openEntries", () => {
  it("lists the saved models first, in the server's order, then the library", () => {
    expect(keys("")).toEqual(["saved-a1", "saved-b2", "saved-c3", "library-active_prosthesis", "library-string_tube_unlike", "library-rigid_body"]);
    expect(openEntries(SAVED, LIBRARY, "   ").map((e) => e.kind)).toEqual(["saved", "saved", "saved", "library", "library", "library"]);
  });

  it("narrows both lists by name and description, ignoring case", () => {
    expect(keys("PROSTHESIS")).toEqual(["saved-a1", "library-active_prosthesis"]);
    expect(keys("string")).toEqual(["library-active_prosthesis", "library-string_tube_unlike"]); // a description and a title
    expect(keys("pendulum")).toEqual(["library-rigid_body"]);
    expect(keys("rigid_body")).toEqual(["library-rigid_body"]); // the library's file name
    expect(keys("nothing like it")).toEqual([]);
  });

  it("needs every word, in any order", () => {
    expect(keys("tuned my")).toEqual(["saved-a1"]);
    expect(keys("string fig.")).toEqual(["library-string_tube_unlike"]);
    expect(keys("string pendulum")).toEqual([]);
  });

  it("finds accented and plain letters alike", () => {
    expect(keys("ressort e")).toEqual(["saved-c3"]);
    expect(keys("RESSORT É")).toEqual(["saved-c3"]);
    expect(keys("é")).toEqual(keys("e")); // é is searched as e
    expect(foldText("Élan Vital")).toBe("elan vital");
  });

  it("takes pattern characters and object keys as plain text", () => {
    expect(keys("(1)")).toEqual(["saved-c3"]);
    expect(keys("__proto__")).toEqual(["saved-b2"]);
    expect(keys("constructor")).toEqual([]);
    expect(keys("[")).toEqual([]);
    expect(() => keys("*+?\\")).not.toThrow();
  });

  it("lists what has arrived while the rest is loading", () => {
    expect(openEntries(null, LIBRARY, "").map((e) => e.kind)).toEqual(["library", "library", "library"]);
    expect(openEntries(SAVED, null, "").map((e) => e.kind)).toEqual(["saved", "saved", "saved"]);
  });
});

describe("search words", () => {
  it("splits on any space and drops blanks", () => {
    expect(searchWords("  Two\tWords \n")).toEqual(["two", "words"]);
    expect(searchWords("")).toEqual([]);
    expect(matchesWords(["anything"], [])).toBe(true);
    expect(matchesWords(["abc", "def"], ["a", "f"])).toBe(true);
    expect(matchesWords(["abc"], ["a", "f"])).toBe(false);
  });
});
