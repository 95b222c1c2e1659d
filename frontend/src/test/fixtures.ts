/** Test fixtures: the element library as the server sends it (a snapshot of GET /api/elements). */
import elements from "./elements.json";
import { indexLibrary, type ElementType } from "../core/library";

export const { library, order } = indexLibrary(elements as ElementType[]);
